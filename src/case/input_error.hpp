#pragma once
// The one error type for bad user input (case files, --set overrides). It carries where the
// problem is (file, line), what (dotted key and its value as written) and why, so that the
// program can print one precise line and exit with code 2 instead of crashing later in a run.
#include <stdexcept>
#include <string>

namespace gridsph {

// Exit status of the program when it stops on an InputError.
constexpr int kInputErrorExitCode = 2;

struct InputError : std::runtime_error {
  std::string file;     // case file or source name
  int line = 0;         // 1-based; 0 if unknown (defaults, --set overrides, derived values)
  std::string key;      // dotted key, e.g. "resolution.dx" or "fluid[1].max"; may be empty
  std::string value;    // the offending value as TOML text; may be empty
  std::string message;  // what is wrong, e.g. "must be > 0"

  InputError(std::string file_, int line_, std::string key_, std::string value_, std::string message_)
      : std::runtime_error(format(file_, line_, key_, value_, message_)),
        file(std::move(file_)),
        line(line_),
        key(std::move(key_)),
        value(std::move(value_)),
        message(std::move(message_)) {}

  // "cases/x.toml:12: resolution.dx = -1: must be > 0" (parts that are unknown are left out).
  static std::string format(const std::string& file, int line, const std::string& key,
                            const std::string& value, const std::string& message) {
    // Plain appends: GCC 12 warns falsely (-Wrestrict) about chains of std::string operator+.
    std::string s = file;
    if (line > 0) s.append(":").append(std::to_string(line));
    s.append(": ");
    if (!key.empty()) {
      s.append(key);
      if (!value.empty()) s.append(" = ").append(value);
      s.append(": ");
    }
    s.append(message);
    return s;
  }
};

}  // namespace gridsph
