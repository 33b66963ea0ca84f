#pragma once
// The output folder of a run: refused before anything runs when it holds something else, when it
// exists without --overwrite, or when it cannot be written.
#include <string>

namespace gridsph {

// Prepares `dir` for a new run (creates dir/frames; with overwrite, first removes a previous
// gridsph run folder), or checks it for a resumed one. Throws InputError naming the folder.
void prepare_output_folder(const std::string& dir, bool overwrite, bool resume);

}  // namespace gridsph
