#pragma once
// The frames of a run folder (gridsph run) or of a compare folder (gridsph compare: compare.csv
// and one run folder per mode, double/, grid/, ...), for the replay. A folder whose run is still
// going is read as far as its frames.pvd (or, for HDF5 frames, frames.hdf.series) goes;
// reload() picks up the frames written since.
#include <string>
#include <vector>

#include "io/vtk_writer.hpp"
#include "view/viewer.hpp"

namespace gridsph::view {

struct RunFolder {
  std::string dir;            // the run folder whose frames are shown
  std::string title;          // case name [mode]
  int dim = 2;
  double dx = 0;
  double domain_lo[3] = {0, 0, 0}, domain_hi[3] = {0, 0, 0};  // absolute (origin applied)
  std::vector<PvdWriter::Frame> frames;      // file names resolved against dir
  std::string reference_dir;                 // compare folders: double's run folder
  std::vector<PvdWriter::Frame> ref_frames;

  // Re-reads the frame list (and the reference's); true when it changed.
  bool reload();
  // Index of the frame nearest to time t.
  size_t nearest(double t) const;
  // Reads frame i; with a reference, the distance of every particle to double's particle of
  // the same id at the same time (empty when double has no frame at that time).
  ViewFrame load(size_t i) const;
};

// path: a run folder or a compare folder; mode: which mode of a compare folder (empty: the
// first of grid, gridf, single, double found). Throws InputError when the folder holds no run.
RunFolder open_run_folder(const std::string& path, const std::string& mode);

}  // namespace gridsph::view
