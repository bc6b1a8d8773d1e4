#include "lvsim/io/errors.hpp"

#include <cstdio>

namespace lvsim {

namespace {

// Control bytes (newline, CR, NUL, ESC...) as \xHH: a message is one line whatever the input held.
std::string oneLine(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (c >= 0x20 && c != 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    }
  }
  return out;
}

}  // namespace

std::string formatInputError(const std::string& file, const std::string& key, long line,
                             const std::string& what) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  if (!key.empty()) s += (s.empty() ? "" : ": ") + key;
  return oneLine(s + (s.empty() ? "" : ": ") + what);
}

InputError::InputError(const std::string& file, const std::string& key, long line,
                       const std::string& what)
    : std::runtime_error(formatInputError(file, key, line, what)) {}

OutputError::OutputError(const std::string& file, const std::string& object, const std::string& what)
    : std::runtime_error(formatInputError(file, object, 0, what)) {}

int exitCodeOf(const std::exception& e) {
  return dynamic_cast<const OutputError*>(&e) ? kExitIo : kExitInput;
}

}  // namespace lvsim
