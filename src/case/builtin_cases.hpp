#pragma once
// Cases compiled into the program, so `gridsph run` works without any file.
namespace gridsph {

// The text of cases/dam_break_2d.toml, byte for byte (a test compares the two; after editing
// the file, paste it again between the raw-string delimiters in builtin_cases.cpp).
const char* default_case_toml();

}  // namespace gridsph
