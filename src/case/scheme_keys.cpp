#include "case/scheme_keys.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace gridsph {

namespace {

template <class E>
double ix(E e) {
  return double(static_cast<int>(e));
}
template <class E>
E as(double v) {
  return static_cast<E>(int(v));
}

std::vector<std::string> kernel_choices() {
  std::vector<std::string> v;
#define GRIDSPH_KERNEL_NAME(key, Type) v.push_back(#key);
  GRIDSPH_FOR_EACH_KERNEL(GRIDSPH_KERNEL_NAME)
#undef GRIDSPH_KERNEL_NAME
  return v;
}

KeyRange above(double lo) { return KeyRange{lo, true}; }
KeyRange at_least(double lo) { return KeyRange{lo, false}; }

// Presets, in the order of the defaults columns below.
const std::vector<std::string> kPresets = {"paper", "modern"};

}  // namespace

const KeyTable<SchemeSpec>& scheme_key_table() {
  using K = KeyDesc<SchemeSpec>;
  static const KeyTable<SchemeSpec> t = {
      "scheme",
      kPresets,
      "the defaults of every key below (a key written explicitly wins); `modern` also makes "
      "`physics.alpha` 0.01 and `physics.beta` 0 unless `[physics]` sets them",
      &SchemeSpec::preset,
      {
          K{"kernel", KeyKind::choice, kernel_choices(), {"cubic", "wendland_c2"}, {},
            "smoothing kernel: the paper's cubic spline (support 2h), Wendland C2 / C4 (2h), "
            "the quintic spline (3h)",
            [](const SchemeSpec& s) { return ix(s.kernel); },
            [](SchemeSpec& s, double v) { s.kernel = as<KernelKind>(v); }},
          K{"density", KeyKind::choice, {"summation", "continuity"}, {"summation", "continuity"}, {},
            "density by the paper's summation (6), or integrated from the continuity equation "
            "(initial density: the hydrostatic column)",
            [](const SchemeSpec& s) { return ix(s.density); },
            [](SchemeSpec& s, double v) { s.density = as<DensityKind>(v); }},
          K{"diffusion", KeyKind::choice, {"none", "molteni", "fourtakas", "antuono"}, {"none", "fourtakas"}, {},
            "density-diffusion term of the continuity equation (Molteni & Colagrossi 2009; "
            "Fourtakas et al. 2019; Antuono et al. 2010, delta-SPH with renormalised density gradients); "
            "needs `density = \"continuity\"`",
            [](const SchemeSpec& s) { return ix(s.diffusion); },
            [](SchemeSpec& s, double v) { s.diffusion = as<DiffusionKind>(v); }},
          K{"diffusion_delta", KeyKind::number, {}, {"0.1"}, KeyRange{0, true, 1},
            "δ of the density-diffusion term",
            [](const SchemeSpec& s) { return s.diffusion_delta; },
            [](SchemeSpec& s, double v) { s.diffusion_delta = v; }},
          K{"viscosity", KeyKind::choice, {"artificial", "laminar"}, {"artificial", "artificial"}, {},
            "Monaghan's artificial viscosity (8) with `physics.alpha`, `physics.beta`, or the laminar "
            "viscosity of Morris et al. (1997) with `nu`",
            [](const SchemeSpec& s) { return ix(s.viscosity); },
            [](SchemeSpec& s, double v) { s.viscosity = as<ViscosityKind>(v); }},
          K{"nu", KeyKind::number, {}, {"1e-6"}, above(0),
            "kinematic viscosity of the laminar term [m²/s]",
            [](const SchemeSpec& s) { return s.nu; },
            [](SchemeSpec& s, double v) { s.nu = v; }},
          K{"integrator", KeyKind::choice, {"leapfrog", "symplectic", "verlet"}, {"leapfrog", "symplectic"}, {},
            "the paper's kick-drift-kick leapfrog (Fig. 1), DualSPHysics' symplectic predictor-corrector, "
            "or DualSPHysics' Verlet with an Euler step every `verlet_every` steps (a continuity density is "
            "kicked as the velocity under leapfrog: stable, but noisier than under the other two)",
            [](const SchemeSpec& s) { return ix(s.integrator); },
            [](SchemeSpec& s, double v) { s.integrator = as<IntegratorKind>(v); }},
          K{"verlet_every", KeyKind::integer, {}, {"40"}, at_least(1),
            "Verlet: an Euler step every N steps",
            [](const SchemeSpec& s) { return double(s.verlet_every); },
            [](SchemeSpec& s, double v) { s.verlet_every = int(v); }},
          K{"time_step", KeyKind::choice, {"monaghan", "dualsphysics"}, {"monaghan", "dualsphysics"}, {},
            "time-step bound: Monaghan (1992) as the paper, or DualSPHysics' force and viscous bounds",
            [](const SchemeSpec& s) { return ix(s.time_step); },
            [](SchemeSpec& s, double v) { s.time_step = as<TimeStepKind>(v); }},
          K{"walls", KeyKind::choice, {"repulsive", "dbc", "mdbc"}, {"repulsive", "repulsive"}, {},
            "wall model: the paper's fixed particles that mirror the fluid and repel it; dynamic "
            "boundary particles (DBC, as DualSPHysics) with a density of their own from the continuity "
            "equation (at least rho0) and the pressure of the EOS; or mDBC (English et al. 2022), the "
            "density extrapolated from a ghost node mirrored into the fluid along each wall particle's "
            "normal; every backend, under mpirun too",
            [](const SchemeSpec& s) { return ix(s.walls); },
            [](SchemeSpec& s, double v) { s.walls = as<WallKind>(v); }},
          K{"wall_slip", KeyKind::choice, {"free", "no_slip"}, {"free", "free"}, {},
            "mdbc: the wall at rest with no viscosity against it (free slip), or moving with the ghost node's "
            "velocity reversed (no slip: zero at the wall face, with viscosity against the walls)",
            [](const SchemeSpec& s) { return ix(s.wall_slip); },
            [](SchemeSpec& s, double v) { s.wall_slip = as<WallSlip>(v); }},
          K{"shifting", KeyKind::choice, {"none", "fickian"}, {"none", "none"}, {},
            "particle shifting after each step's drift: none, or Lind et al. (2012)'s Fickian shift "
            "-A h v dt grad C (v the speed) down the particle concentration's gradient (not at the free surface)",
            [](const SchemeSpec& s) { return ix(s.shifting); },
            [](SchemeSpec& s, double v) { s.shifting = as<ShiftingKind>(v); }},
          K{"shifting_coef", KeyKind::number, {}, {"2"}, above(0),
            "A of the Fickian shift (Skillen et al. 2013 and DualSPHysics: 2)",
            [](const SchemeSpec& s) { return s.shifting_coef; },
            [](SchemeSpec& s, double v) { s.shifting_coef = v; }},
          K{"shifting_surface", KeyKind::number, {}, {"0.75"}, KeyRange{0, false, 1},
            "a particle whose divergence of position is below this times the dimension is at the free "
            "surface and not shifted (DualSPHysics' ShiftTFS: 1.5 in 2D)",
            [](const SchemeSpec& s) { return s.shifting_surface; },
            [](SchemeSpec& s, double v) { s.shifting_surface = v; }},
      }};
  return t;
}

SchemeSpec scheme_preset(const std::string& preset) {
  const auto& t = scheme_key_table();
  const size_t i = t.preset_index(preset);
  if (i == t.presets.size()) throw std::out_of_range("unknown scheme preset " + preset);
  return t.preset_spec(i);
}

SchemeSpec read_scheme(const toml::table* t, const TomlContext& ctx) {
  SchemeSpec s = scheme_key_table().read(t, ctx);
  if (s.diffusion != DiffusionKind::none && s.density != DensityKind::continuity) {
    // Located at the key written explicitly (the preset may have set the other).
    const toml::node* n = t ? t->get("diffusion") : nullptr;
    const std::string diffusion = toml_quote(scheme_key_table().keys[2].choices[size_t(s.diffusion)]);
    if (!n) n = t ? t->get("density") : nullptr;
    const bool at_diffusion = !t || t->get("diffusion");
    ctx.fail(n, at_diffusion ? "scheme.diffusion" : "scheme.density",
             at_diffusion ? "a density-diffusion term needs scheme.density = \"continuity\" (it is added to the "
                            "continuity equation), but scheme.density is \"summation\"; set scheme.diffusion = "
                            "\"none\" or scheme.density = \"continuity\""
                          : "scheme.density = \"summation\" cannot have the density diffusion scheme.diffusion = " +
                                diffusion + " (of the preset; the term is added to the continuity equation); "
                                "set scheme.diffusion = \"none\"",
             t);
  }
  return s;
}

std::string write_scheme_toml(const SchemeSpec& s) { return scheme_key_table().write(s); }

std::string scheme_summary(const SchemeSpec& s) {
  const auto& keys = scheme_key_table().keys;
  auto name = [&](size_t key, int value) { return keys[key].choices[size_t(value)]; };
  std::string out = s.preset + ": " + kernel_name(s.kernel) + ", " + name(1, int(s.density));
  if (s.diffusion != DiffusionKind::none)
    out += " + " + name(2, int(s.diffusion)) + " (delta " + fmt::format("{:g}", s.diffusion_delta) + ")";
  out += ", " + name(4, int(s.viscosity)) + " viscosity";
  if (s.viscosity == ViscosityKind::laminar) out += fmt::format(" (nu {:g} m^2/s)", s.nu);
  out += ", " + name(6, int(s.integrator)) + ", " + name(8, int(s.time_step)) + " time step";
  if (s.walls != WallKind::repulsive) out += ", " + name(9, int(s.walls)) + " walls";
  if (s.walls == WallKind::mdbc) out += " (" + name(10, int(s.wall_slip)) + ")";
  if (s.shifting != ShiftingKind::none)
    out += ", " + name(11, int(s.shifting)) + " shifting" + fmt::format(" (A {:g})", s.shifting_coef);
  if (!is_paper_scheme(s) && s.preset == "paper") out = "paper with changes" + out.substr(5);
  return out;
}

std::string scheme_keys_markdown() { return scheme_key_table().markdown(); }

SchemePhysicsDefaults scheme_physics_defaults(const std::string& preset) {
  if (preset == "modern") return {0.01, 0.0};
  return {};
}

bool is_paper_scheme(const SchemeSpec& s) {
  const SchemeSpec p = scheme_preset("paper");
  return s.kernel == p.kernel && s.density == p.density && s.diffusion == p.diffusion &&
         s.viscosity == p.viscosity && s.integrator == p.integrator && s.time_step == p.time_step && s.walls == p.walls &&
         s.shifting == p.shifting;
}

}  // namespace gridsph
