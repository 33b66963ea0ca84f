#pragma once
// Each subcommand registers itself on the CLI11 app; main() only wires them and maps errors to
// exit codes (2 bad input, 3 simulation failure, 130 interrupted).
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "case/case_reader.hpp"
#include "model/case_config.hpp"

namespace gridsph::app {

void add_run_command(CLI::App& app);
void add_check_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_view_command(CLI::App& app);
void add_plot_command(CLI::App& app);
void add_convert_command(CLI::App& app);

// What --view and `gridsph view` say in a build without the view.
inline constexpr const char* kNoViewMessage =
    "this gridsph was built without the live view: GLFW, libepoxy, Dear ImGui or stb were not found when it was "
    "configured (install them with scripts/install_deps.sh, then configure and build again)";

// Loads a case (the built-in 2D dam break when path is empty) with --set overrides applied.
CaseConfig load_case(const std::string& path, const std::vector<std::string>& sets);
// The same as a loader that can read it again with more overrides.
CaseLoader case_loader(const std::string& path, const std::vector<std::string>& sets);

// Exit code a command asks main() to return.
extern int g_exit_code;

}  // namespace gridsph::app
