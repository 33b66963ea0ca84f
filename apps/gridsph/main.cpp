// gridsph: weakly compressible SPH in double, single and computational-grid precision.
#include <fmt/format.h>

#include <exception>

#include "case/input_error.hpp"
#include "commands.hpp"
#include "parallel.hpp"
#include "model/solver.hpp"

namespace gridsph::app {
int g_exit_code = 0;
}

int main(int argc, char** argv) {
  using namespace gridsph;
  app::start_parallel(argc, argv);
  // In a decomposed run every rank reads the same case and meets the same input errors: the root
  // reports them; another failure on one rank alone stops them all.
  const bool root = app::run_group().root();
  auto error = [&](const std::exception& e) {
    if (root) fmt::print(stderr, "gridsph: error: {}\n", e.what());
  };
  CLI::App app{"gridsph - SPH fluid simulation with a computational grid for precision per unit of speed"};
  app.set_version_flag("--version", std::string("gridsph ") + GRIDSPH_VERSION);
  app.require_subcommand(1);
  app::add_run_command(app);
  app::add_check_command(app);
  app::add_compare_command(app);
  app::add_bench_command(app);
  app::add_view_command(app);
  app::add_plot_command(app);
  app::add_convert_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kInputErrorExitCode;
  } catch (const InputError& e) {
    error(e);
    return kInputErrorExitCode;
  } catch (const BackendUnavailable& e) {
    error(e);
    return kInputErrorExitCode;
  } catch (const std::invalid_argument& e) {
    error(e);
    return kInputErrorExitCode;
  } catch (const std::exception& e) {
    fmt::print(stderr, "gridsph: error{}: {}\n",
               app::is_parallel() ? fmt::format(" (rank {})", app::run_group().rank()) : std::string(), e.what());
    app::abort_all(1);
  }
  return app::g_exit_code;
}
