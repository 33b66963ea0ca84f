#include "commands.hpp"
namespace gridsph::app {
void add_bench_command(CLI::App&) {}
}  // namespace gridsph::app
