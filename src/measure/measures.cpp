#include "measure/measures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "case/input_error.hpp"
#include "core/physics/kernel_list.hpp"

namespace gridsph {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kGateQuantum = 1.0 / double(int64_t(1) << 36);  // of V0 c0 / thickness (measures.hpp)
constexpr int kMaxElevationSamples = 8192;

std::string suffixed(const std::string& name, int k, int count) {
  return count > 1 ? fmt::format("{}_{}", name, k) : name;
}

void add_point(std::vector<double>& pts, const CaseConfig& c, const double* x) {
  for (int d = 0; d < 3; ++d) pts.push_back(d < c.dim ? x[d] + c.origin[size_t(d)] : 0.0);
}

// Two unit vectors spanning the plane normal to n (3D), or the tangent (2D, in u).
void plane_axes(const MeasureVec& n, int dim, double* u, double* w) {
  for (int d = 0; d < 3; ++d) u[d] = w[d] = 0;
  if (dim == 2) {
    u[0] = -n[1], u[1] = n[0];
    return;
  }
  int least = 0;  // the axis least along n
  for (int d = 1; d < 3; ++d)
    if (std::fabs(n[size_t(d)]) < std::fabs(n[size_t(least)])) least = d;
  double e[3] = {0, 0, 0};
  e[least] = 1;
  u[0] = n[1] * e[2] - n[2] * e[1], u[1] = n[2] * e[0] - n[0] * e[2], u[2] = n[0] * e[1] - n[1] * e[0];
  const double len = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  for (int d = 0; d < 3; ++d) u[d] /= len;
  w[0] = n[1] * u[2] - n[2] * u[1], w[1] = n[2] * u[0] - n[0] * u[2], w[2] = n[0] * u[1] - n[1] * u[0];
}

// The sample offsets of a sensor face (in the case frame, relative to its centre).
std::vector<MeasureVec> face_samples(const PointMeasure& m, int dim, double dx) {
  if (m.face == "none") return {MeasureVec{0, 0, 0}};
  double u[3], w[3];
  plane_axes(m.face_normal, dim, u, w);
  const int per_side = std::max(1, int(std::ceil(m.face_size / (0.5 * dx))));
  const double s = m.face_size / per_side;
  std::vector<MeasureVec> out;
  for (int i = 0; i < per_side; ++i) {
    const double a = (i + 0.5) * s - 0.5 * m.face_size;
    if (dim == 2) {
      out.push_back({a * u[0], a * u[1], 0});
      continue;
    }
    for (int j = 0; j < per_side; ++j) {
      const double b = (j + 0.5) * s - 0.5 * m.face_size;
      if (m.face == "disc" && a * a + b * b > 0.25 * m.face_size * m.face_size) continue;
      out.push_back({a * u[0] + b * w[0], a * u[1] + b * w[1], a * u[2] + b * w[2]});
    }
  }
  if (out.empty()) out.push_back({0, 0, 0});
  return out;
}

CompiledMeasure compile_point(const PointMeasure& m, const CaseConfig& c) {
  CompiledMeasure cm;
  cm.kind = CompiledMeasure::point;
  cm.common = m;
  cm.dim = c.dim;
  cm.threshold = m.dry_threshold;
  std::vector<MeasureVec> at = m.at;
  if (m.n > 0) {
    at.clear();
    for (int k = 0; k < m.n; ++k) {
      const double f = double(k) / double(m.n - 1);
      MeasureVec x{0, 0, 0};
      for (int d = 0; d < c.dim; ++d) x[size_t(d)] = m.from[size_t(d)] + f * (m.to[size_t(d)] - m.from[size_t(d)]);
      at.push_back(x);
    }
  }
  const std::vector<MeasureVec> face = face_samples(m, c.dim, c.dx);
  cm.targets = int(at.size());
  cm.samples = int(face.size());
  cm.columns = {"t", "step"};
  const char* vn[3] = {"vx", "vy", "vz"};
  for (int k = 0; k < cm.targets; ++k) {
    cm.columns.push_back(suffixed("p", k, cm.targets));
    cm.columns.push_back(suffixed("rho", k, cm.targets));
    for (int d = 0; d < c.dim; ++d) cm.columns.push_back(suffixed(vn[d], k, cm.targets));
    for (const MeasureVec& o : face) {
      double x[3];
      for (int d = 0; d < 3; ++d) x[d] = at[size_t(k)][size_t(d)] + o[size_t(d)];
      add_point(cm.points, c, x);
    }
  }
  return cm;
}

CompiledMeasure compile_elevation(const ElevationMeasure& m, const CaseConfig& c) {
  CompiledMeasure cm;
  cm.kind = CompiledMeasure::elevation;
  cm.common = m;
  cm.dim = c.dim;
  cm.threshold = m.threshold;
  const int up = c.dim - 1;
  cm.origin_up = c.origin[size_t(up)];
  cm.dz = 2 * c.dx;  // coarse; the fine pass is dz / kRefine = dx / 4
  int n = int(std::floor((m.to - m.from) / cm.dz)) + 1;
  if (n > kMaxElevationSamples) n = kMaxElevationSamples, cm.dz = (m.to - m.from) / (n - 1);
  cm.samples = std::max(n, 2);
  cm.z0 = m.from;
  cm.targets = int(m.at.size());
  cm.columns = {"t", "step"};
  for (int k = 0; k < cm.targets; ++k) {
    cm.columns.push_back(suffixed("eta", k, cm.targets));
    double x[3] = {0, 0, 0};
    for (int d = 0; d < up; ++d) x[d] = m.at[size_t(k)][size_t(d)];
    for (int d = 0; d < 2; ++d) cm.line_xy.push_back(d < up ? x[d] + c.origin[size_t(d)] : 0.0);
    for (int s = 0; s < cm.samples; ++s) {
      x[up] = m.from + s * cm.dz;
      add_point(cm.points, c, x);
    }
  }
  return cm;
}

CompiledMeasure compile_flow(const FlowMeasure& m, const CaseConfig& c, const SolverSetup& setup) {
  CompiledMeasure cm;
  cm.kind = CompiledMeasure::flow;
  cm.common = m;
  cm.dim = c.dim;
  cm.targets = 1;
  cm.samples = 0;
  cm.columns = {"t", "step", "Q", "mass_flow"};
  const PhysicsParams& ph = setup.physics;
  FlowGate g;
  for (int d = 0; d < c.dim; ++d) g.centre[d] = m.centre[size_t(d)] + c.origin[size_t(d)], g.normal[d] = m.normal[size_t(d)];
  // 4 dx by default: the weight's h is then dx, and the cubic spline of h = dx sums to exactly 1 over
  // a lattice of spacing dx, whatever its offset from the gate (a B-spline's partition of unity).
  const double thickness = m.thickness > 0 ? m.thickness : 4 * c.dx;
  g.half_thickness = 0.5 * thickness;
  if (c.dim == 2) {
    plane_axes(m.normal, 2, g.u, g.w);
    g.half_u = 0.5 * m.size[0];
  } else if (m.radius > 0) {
    plane_axes(m.normal, 3, g.u, g.w);
    g.radius = m.radius;
  } else {  // a rectangle across an axis: a along the lower other axis, b along the higher
    int axis = 0;
    for (int d = 0; d < 3; ++d)
      if (std::fabs(m.normal[size_t(d)]) == 1) axis = d;
    const int ua = axis == 0 ? 1 : 0, wa = axis == 2 ? 1 : 2;
    g.u[ua] = 1, g.w[wa] = 1;
    g.half_u = 0.5 * m.size[0], g.half_w = 0.5 * m.size[1];
  }
  const double c0 = ph.c0 > 0 ? ph.c0 : 1.0;
  g.volume_quantum = kGateQuantum * (ph.mass / ph.rho0) * c0 / thickness;
  g.mass_quantum = kGateQuantum * ph.mass * c0 / thickness;
  cm.gates.push_back(g);
  return cm;
}

// The highest of a line's coarse samples at or above the threshold, -1 if none.
int highest_wet(const double* sums, double threshold, int samples) {
  for (int s = samples - 1; s >= 0; --s)
    if (sums[size_t(s) * kPointSums] >= threshold) return s;
  return -1;
}

CompiledMeasure compile_force(const ForceMeasure& m, const CaseConfig& c, const SolverSetup& setup, size_t index) {
  CompiledMeasure cm;
  cm.kind = CompiledMeasure::force;
  cm.common = m;
  cm.dim = c.dim;
  cm.targets = 1;
  cm.samples = 0;
  cm.columns = {"t", "step", "Fx", "Fy"};
  if (c.dim == 3) cm.columns.insert(cm.columns.end(), {"Fz", "Mx", "My", "Mz"});
  else cm.columns.push_back("Mz");
  ForcePart part;
  for (int d = 0; d < c.dim; ++d) {
    part.lo[d] = m.min[size_t(d)] + c.origin[size_t(d)];
    part.hi[d] = m.max[size_t(d)] + c.origin[size_t(d)];
    part.about[d] = m.about[size_t(d)] + c.origin[size_t(d)];
  }
  const PhysicsParams& ph = setup.physics;
  const double c0 = ph.c0 > 0 ? ph.c0 : 1.0;
  part.force_quantum = kGateQuantum * ph.mass * c0 * c0 / ph.h;
  part.moment_quantum = part.force_quantum * ph.h;
  size_t inside = 0;
  const size_t nb = setup.n_boundary();
  for (size_t j = 0; j < nb; ++j) {
    bool in = true;
    for (int d = 0; d < c.dim; ++d) {
      const double y = setup.boundary_pos[j * size_t(c.dim) + size_t(d)];
      in = in && y >= part.lo[d] && y <= part.hi[d];
    }
    inside += in;
  }
  if (inside == 0)
    throw InputError(c.source, 0, fmt::format("measure.force[{}].min", index), "",
                     "the box min .. max holds no boundary particle (a wall face, a [[wall]] or the [tank]'s layers)");
  cm.parts.push_back(part);
  return cm;
}

}  // namespace

std::vector<double> CompiledMeasure::fine_points(const double* ps) const {
  std::vector<double> pts;
  if (kind != elevation) return pts;
  const int up = dim - 1;
  for (int k = 0; k < targets; ++k) {
    const int s = highest_wet(ps + size_t(k) * size_t(samples) * kPointSums, threshold, samples);
    const double base = s >= 0 && s < samples - 1 ? z0 + s * dz : z0;  // unused where there is no bracket
    for (int i = 1; i < kRefine; ++i) {
      double x[3] = {line_xy[size_t(2 * k)], line_xy[size_t(2 * k + 1)], 0.0};
      x[up] = base + origin_up + i * dz / kRefine;
      for (int d = up + 1; d < 3; ++d) x[d] = 0;
      pts.insert(pts.end(), x, x + 3);
    }
  }
  return pts;
}

std::vector<double> CompiledMeasure::values(const double* ps, const int64_t* gs, const int64_t* fs,
                                            const double* fine_sums) const {
  std::vector<double> out;
  if (kind == force) {
    const ForcePart& p = parts[0];
    for (int d = 0; d < dim; ++d) out.push_back(double(fs[d]) * p.force_quantum);
    if (dim == 3)
      for (int d = 0; d < 3; ++d) out.push_back(double(fs[3 + d]) * p.moment_quantum);
    else
      out.push_back(double(fs[5]) * p.moment_quantum);
    return out;
  }
  if (kind == flow) {
    for (size_t k = 0; k < gates.size(); ++k) {
      out.push_back(double(gs[kGateSums * k]) * gates[k].volume_quantum);
      out.push_back(double(gs[kGateSums * k + 1]) * gates[k].mass_quantum);
    }
    return out;
  }
  for (int k = 0; k < targets; ++k) {
    const double* t = ps + size_t(k) * size_t(samples) * kPointSums;
    if (kind == elevation) {
      const int s = highest_wet(t, threshold, samples);
      double eta = kNaN;
      if (s == samples - 1) {
        eta = z0 + s * dz;
      } else if (s >= 0) {  // between coarse s and s + 1: the fine samples, then linear
        const double* f = fine_sums + size_t(k) * (kRefine - 1) * kPointSums;
        double prev = t[size_t(s) * kPointSums];
        int at = 0;  // the last fine interval's lower end at or above the threshold
        for (int i = 1; i < kRefine; ++i) {
          if (f[size_t(i - 1) * kPointSums] >= threshold) at = i, prev = f[size_t(i - 1) * kPointSums];
        }
        const double above = at + 1 < kRefine ? f[size_t(at) * kPointSums] : t[size_t(s + 1) * kPointSums];
        eta = z0 + (s + (at + (prev - threshold) / (prev - above)) / kRefine) * dz;
      }
      out.push_back(eta);
      continue;
    }
    double p = 0, rho = 0, v[3] = {0, 0, 0};
    int wet = 0;
    for (int s = 0; s < samples; ++s) {
      const double* q = t + size_t(s) * kPointSums;
      if (!(q[0] >= threshold)) continue;
      ++wet;
      p += q[1] / q[0];
      rho += q[2] / q[0];
      for (int d = 0; d < dim; ++d) v[d] += q[3 + d] / q[0];
    }
    if (wet == 0) {
      for (int j = 0; j < 2 + dim; ++j) out.push_back(kNaN);
      continue;
    }
    out.push_back(p / samples);  // a dry part of a sensor's face carries no load
    out.push_back(rho / wet);
    for (int d = 0; d < dim; ++d) out.push_back(v[d] / wet);
  }
  return out;
}

std::vector<CompiledMeasure> compile_measures(const CaseConfig& cfg, const SolverSetup& setup) {
  std::vector<CompiledMeasure> out;
  for (const auto& m : cfg.measures.points) out.push_back(compile_point(m, cfg));
  for (const auto& m : cfg.measures.elevations) out.push_back(compile_elevation(m, cfg));
  for (const auto& m : cfg.measures.flows) out.push_back(compile_flow(m, cfg, setup));
  for (size_t k = 0; k < cfg.measures.forces.size(); ++k) out.push_back(compile_force(cfg.measures.forces[k], cfg, setup, k));
  return out;
}

MeasureBatch batch_of(const std::vector<CompiledMeasure>& ms, const std::vector<size_t>& which) {
  MeasureBatch b;
  for (size_t k : which) {
    const CompiledMeasure& m = ms[k];
    b.point_at.push_back(b.query.n_points());
    b.gate_at.push_back(b.query.gates.size());
    b.part_at.push_back(b.query.parts.size());
    b.query.points.insert(b.query.points.end(), m.points.begin(), m.points.end());
    b.query.gates.insert(b.query.gates.end(), m.gates.begin(), m.gates.end());
    b.query.parts.insert(b.query.parts.end(), m.parts.begin(), m.parts.end());
  }
  return b;
}

}  // namespace gridsph
