#include "io/errors.hpp"

namespace lvsim {

std::string formatInputError(const std::string& file, const std::string& key, long line,
                             const std::string& what) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  if (!key.empty()) s += (s.empty() ? "" : ": ") + key;
  return s + (s.empty() ? "" : ": ") + what;
}

InputError::InputError(const std::string& file, const std::string& key, long line,
                       const std::string& what)
    : std::runtime_error(formatInputError(file, key, line, what)) {}

}  // namespace lvsim
