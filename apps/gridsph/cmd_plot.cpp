// gridsph plot RUN_DIR [NAME...]: PNGs of a run's measures over time (measure/NAME.csv ->
// RUN_DIR/plots/NAME.png) by scripts/plot_measures.py, with the reference data that the case names
// for a measure (reference = "file.csv") drawn over it.
#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

#include "commands.hpp"
#include "option_checks.hpp"
#include "scripts_dir.hpp"

namespace fs = std::filesystem;

namespace gridsph::app {

namespace {
struct PlotArgs {
  std::string run_dir;
  std::vector<std::string> names;
  std::string out;
};
}  // namespace

void add_plot_command(CLI::App& app) {
  auto args = std::make_shared<PlotArgs>();
  auto* cmd = app.add_subcommand("plot", "Draw a run's measures (measure/*.csv) over time, with their reference data");
  cmd->add_option("run_dir", args->run_dir, "The run's output folder")->required();
  cmd->add_option("names", args->names, "The measures to draw (default: all of them)");
  cmd->add_option("--out", args->out, "Folder of the PNGs (default: RUN_DIR/plots)");
  cmd->callback([args] {
    const fs::path dir(args->run_dir);
    std::error_code ec;
    if (!fs::is_directory(dir / "measure", ec))
      bad_option("run_dir", args->run_dir,
                 "holds no measure/ folder (a run writes one when its case has [[measure.point]], "
                 "[[measure.elevation]] or [[measure.flow]] tables)");
    for (const std::string& n : args->names)
      if (!fs::is_regular_file(dir / "measure" / (n + ".csv"), ec))
        bad_option("names", n, fmt::format("is not a measure of this run (no {})", (dir / "measure" / (n + ".csv")).string()));
    std::vector<std::string> tried;
    const std::string script = find_script("plot_measures.py", tried);
    if (script.empty()) {
      std::string where;
      for (const auto& t : tried) where += "\n  " + t;
      fmt::print(stderr, "gridsph plot: scripts/plot_measures.py not found; looked for:{}\n"
                         "  (set GRIDSPH_SCRIPTS_DIR, or run from the source tree)\n", where);
      g_exit_code = 1;
      return;
    }
    std::string command = "/usr/bin/python3 " + shell_quote(script) + " " + shell_quote(args->run_dir);
    for (const std::string& n : args->names) command += " " + shell_quote(n);
    if (!args->out.empty()) command += " --out " + shell_quote(args->out);
    const int rc = std::system(command.c_str());
    if (rc != 0) {
      fmt::print(stderr, "gridsph plot: the plot script failed (status {})\n", rc);
      g_exit_code = 1;
    }
  });
}

}  // namespace gridsph::app
