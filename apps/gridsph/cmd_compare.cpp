#include "commands.hpp"
namespace gridsph::app {
void add_compare_command(CLI::App&) {}
}  // namespace gridsph::app
