#pragma once
// Shared by the libFuzzer harnesses: the readers take file names, so each input is written to a
// file in a private scratch directory (on /dev/shm when it exists) next to copies of the files a
// case may name (vehicle_small.toml, the measured wind CSV). A reader may throw the project's error
// types and std::invalid_argument / std::domain_error (the model's input checks); anything else -
// a crash, a sanitizer report, another exception, a hang - is a finding (scripts/fuzz.sh).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "lvsim/io/errors.hpp"

namespace lvsim::fuzz {

// Never freed: the exit handler that removes the directory runs after static destructors.
inline const std::string& scratchDir() {
  static const std::string* const dir = new std::string([] {
    namespace fs = std::filesystem;
    const fs::path base = fs::exists("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    const fs::path d = base / ("lvsim-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(d);
    const fs::path src = LVSIM_SOURCE_DIR;
    fs::copy_file(src / "tests/data/vehicle_small.toml", d / "vehicle_small.toml", fs::copy_options::overwrite_existing);
    fs::copy_file(src / "configs/wind/example_measured_synthetic.csv", d / "wind.csv",
                  fs::copy_options::overwrite_existing);
    std::atexit([] { std::filesystem::remove_all(scratchDir()); });
    return d.string();
  }());
  return *dir;
}

// Writes the input to scratchDir()/name and returns the path.
inline std::string writeInput(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const std::string path = scratchDir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// Runs f; the expected error types are swallowed, every other exception escapes (and aborts).
template <class F>
void expectOnlyInputErrors(F&& f) {
  try {
    f();
  } catch (const InputError&) {
  } catch (const std::invalid_argument&) {
  } catch (const std::domain_error&) {
  }
}

}  // namespace lvsim::fuzz
