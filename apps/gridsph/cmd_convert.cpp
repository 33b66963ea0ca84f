// gridsph convert RUN_DIR --to vtp|hdf5: a run's frames in the other format, beside the ones it
// wrote (frames/*.vtp and frames.pvd, or frames/*.hdf and frames.hdf.series), for sharing
// and for tools that read only one of them. Every particle and every field the frame holds is
// carried over; positions are the frame's doubles.
#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "commands.hpp"
#include "io/frame_files.hpp"
#include "io/vtk_writer.hpp"
#include "io/vtkhdf_writer.hpp"
#include "option_checks.hpp"

namespace fs = std::filesystem;

namespace gridsph::app {

namespace {
struct ConvertArgs {
  std::string run_dir, to, out;
  int compression = 0;
};
}  // namespace

void add_convert_command(CLI::App& app) {
  auto args = std::make_shared<ConvertArgs>();
  auto* cmd = app.add_subcommand("convert", "Write a run's frames in the other format (vtp <-> hdf5)");
  cmd->add_option("run_dir", args->run_dir, "The run's output folder")->required();
  cmd->add_option("--to", args->to, "vtp or hdf5")->required();
  cmd->add_option("--out", args->out, "Folder to write into (default: RUN_DIR)");
  cmd->add_option("--compression", args->compression, "hdf5: deflate level 0-9 (default 0)");
  cmd->callback([args] {
    if (args->to != "vtp" && args->to != "hdf5") bad_option("--to", args->to, "must be vtp or hdf5");
    if (args->compression < 0 || args->compression > 9)
      bad_option("--compression", std::to_string(args->compression), "must be in [0, 9]");
    if (args->to == "hdf5" && !hdf5_frames_available())
      bad_option("--to", args->to, "this build has no HDF5 (install libhdf5-openmpi-dev and rebuild)");
    const fs::path dir(args->run_dir);
    if (!fs::is_regular_file(dir / "case.toml"))
      bad_option("run_dir", args->run_dir, "holds no case.toml (not a gridsph run folder)");
    const CaseConfig cfg = load_case((dir / "case.toml").string(), {});
    const std::vector<PvdWriter::Frame> frames = run_frame_list(args->run_dir);
    if (frames.empty()) bad_option("run_dir", args->run_dir, "holds no frames (frames.pvd or frames.hdf.series)");
    const fs::path out = args->out.empty() ? dir : fs::path(args->out);
    fs::create_directories(out / "frames");
    PvdWriter pvd((out / "frames.pvd").string());
    VtkHdfSeries series((out / "frames.hdf.series").string());
    const VtkHdfOptions h5{output_field_names(), "double", args->compression};
    for (const PvdWriter::Frame& f : frames) {
      Snapshot s = read_frame(f.file, cfg.dim);
      s.t = f.time;
      const std::string name = fs::path(f.file).stem().string();
      if (args->to == "vtp") {
        write_vtp((out / "frames" / (name + ".vtp")).string(), s);
        pvd.add(f.time, "frames/" + name + ".vtp");
      } else {
        write_vtkhdf((out / "frames" / (name + ".hdf")).string(), s, h5, nullptr);
        series.add(f.time, "frames/" + name + ".hdf");
      }
    }
    if (args->to == "vtp") pvd.write();
    else series.write();
    fmt::print("{} frames written as {} into {}\n", frames.size(), args->to,
               (out / (args->to == "vtp" ? "frames.pvd" : "frames.hdf.series")).string());
  });
}

}  // namespace gridsph::app
