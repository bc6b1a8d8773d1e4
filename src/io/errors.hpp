#pragma once
// Input errors: one line naming the file, the key (and line where known) and what is wrong.
#include <stdexcept>
#include <string>

namespace lvsim {

class InputError : public std::runtime_error {
 public:
  // line <= 0: unknown. Message: "FILE:LINE: KEY: WHAT" (parts that are unknown are left out).
  InputError(const std::string& file, const std::string& key, long line, const std::string& what);
};

std::string formatInputError(const std::string& file, const std::string& key, long line,
                             const std::string& what);

}  // namespace lvsim
