#include "lvsim/io/input_limits.hpp"

#include <filesystem>
#include <system_error>

#include "lvsim/io/errors.hpp"

namespace lvsim {

void requireInputFile(const std::string& file, const std::string& key) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(file, ec);
  if (ec || !fs::exists(st)) throw InputError(file, key, 0, "cannot open file");
  if (!fs::is_regular_file(st)) throw InputError(file, key, 0, "not a regular file");
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec) throw InputError(file, key, 0, "cannot read the file size: " + ec.message());
  if (size > kMaxInputBytes)
    throw InputError(file, key, 0, "file too large (" + std::to_string(size) + " bytes; limit " +
                                       std::to_string(kMaxInputBytes) + ")");
}

}  // namespace lvsim
