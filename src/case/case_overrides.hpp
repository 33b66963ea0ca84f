#pragma once
// Command-line overrides ("--set KEY=VALUE") applied to a parsed case table before validation,
// so an overridden value is checked exactly like one written in the file.
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "case/toml_context.hpp"

namespace gridsph {

// KEY is dotted ("resolution.dx", "fluid[0].max", "gauges.probe[1].position"); VALUE is any TOML
// value ("0.002", "[0, 1]", "\"grid\""), or else taken as a bare string (run.precision=grid).
// Throws InputError for a malformed item, an unknown key or an array index out of range.
void apply_overrides(toml::table& root, const std::vector<std::string>& sets, const TomlContext& ctx);

}  // namespace gridsph
