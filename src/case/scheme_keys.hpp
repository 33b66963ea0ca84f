#pragma once
// The case file's [scheme] table (docs/physics.md, "Scheme"), described once by a KeyTable
// (case/key_table.hpp): the schema's keys, the reader, the writer and the README's table.
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "case/key_table.hpp"
#include "case/toml_context.hpp"
#include "model/case_config.hpp"

namespace gridsph {

// The descriptor of [scheme]: presets "paper" (the default) and "modern", and every key.
const KeyTable<SchemeSpec>& scheme_key_table();

// The scheme of a preset with no key overridden; throws std::out_of_range for an unknown name.
SchemeSpec scheme_preset(const std::string& preset);

// Reads [scheme] (t null: absent, the paper's scheme). Throws InputError naming the key and value
// for a wrong type, an unknown name (with a did-you-mean), a value out of range, or a density
// diffusion with the summation density.
SchemeSpec read_scheme(const toml::table* t, const TomlContext& ctx);

// "\n[scheme]\n..." with the preset and every key explicit (read back to the same SchemeSpec).
std::string write_scheme_toml(const SchemeSpec& s);

// One line for messages, run.json and bench: "modern: wendland_c2, continuity + fourtakas (delta 0.1),
// artificial viscosity, symplectic, dualsphysics time step".
std::string scheme_summary(const SchemeSpec& s);

// The README's table of the [scheme] keys (markdown).
std::string scheme_keys_markdown();

// The defaults a preset gives keys of other sections: [physics] alpha and beta (the paper's 1 and
// 1; modern: DualSPHysics' 0.01 and 0). A key written explicitly in [physics] wins.
struct SchemePhysicsDefaults {
  double alpha = 1.0, beta = 1.0;
};
SchemePhysicsDefaults scheme_physics_defaults(const std::string& preset);

// Components as the paper runs them (kernel, density, diffusion, viscosity, integrator, time step, walls;
// PhysicsParams::paper_scheme's test). Its parameters (delta, nu, verlet_every) do not count.
bool is_paper_scheme(const SchemeSpec& s);

}  // namespace gridsph
