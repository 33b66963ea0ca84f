#pragma once
// Case files: TOML text -> validated CaseConfig, and back. Every problem with the input is an
// InputError naming file, line, key and value (see input_error.hpp); nothing is generated before
// the whole case, including its estimated memory, has been checked.
#include <functional>
#include <string>
#include <vector>

#include "model/case_config.hpp"

namespace gridsph {

// Reads and validates a case file. `sets` are command-line overrides "KEY=VALUE" (dotted keys,
// e.g. "resolution.dx=0.002", "run.precision=grid"), applied before validation.
CaseConfig read_case_file(const std::string& path, const std::vector<std::string>& sets = {});

// The same for TOML text; source_name is used in messages and stored as CaseConfig::source.
CaseConfig read_case_string(const std::string& toml_text, const std::string& source_name,
                            const std::vector<std::string>& sets = {});

// A case that can be read again with extra overrides appended to the ones it was given (the
// bench's dx search): each call validates the whole case.
using CaseLoader = std::function<CaseConfig(const std::vector<std::string>& extra_sets)>;
CaseLoader case_file_loader(const std::string& path, const std::vector<std::string>& sets = {});
CaseLoader case_text_loader(const std::string& toml_text, const std::string& source_name,
                            const std::vector<std::string>& sets = {});

// The resolved case as TOML (every value explicit, doubles in shortest round-trip form), which
// read_case_string reads back to an identical CaseConfig. Stored in each run's output folder.
std::string write_case_toml(const CaseConfig& c);

}  // namespace gridsph
