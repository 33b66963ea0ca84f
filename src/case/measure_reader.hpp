#pragma once
// The [[measure.point]], [[measure.elevation]], [[measure.flow]] and [[measure.force]] tables of a case file into
// CaseConfig::measures, validated against the case's dimension and domain (every error names the
// file, key and value), and back to TOML for the run's case.toml.
#include <string>

#include <toml++/toml.h>

#include "case/toml_context.hpp"
#include "model/case_config.hpp"

namespace gridsph {

// After [domain], [resolution] and [time] were read into c.
void read_measures(const TomlContext& ctx, const toml::table& root, CaseConfig& c);

// The tables as write_case_toml writes them (every key explicit), "" when there are none.
std::string write_measures_toml(const CaseConfig& c);

}  // namespace gridsph
