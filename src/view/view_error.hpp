#pragma once
#include <stdexcept>

namespace gridsph::view {

// No window can be opened (no DISPLAY, no X server, no OpenGL 3.3): the program stops with exit
// code 2 and this message before a run starts.
struct ViewUnavailable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace gridsph::view
