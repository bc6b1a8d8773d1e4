#pragma once
// Resource limits of the input readers: every input that sizes the work (file size, time nodes,
// beam elements, integration steps, output samples) is bounded, so a typo such as step = 1e-20
// is a one-line error instead of an exhausted memory or a run without end. The bounds are far
// above any real vehicle (the reference vehicle: 12 kB, 60 nodes, 120 elements, 16 163 samples).
#include <cstdint>
#include <string>

namespace lvsim {

constexpr std::uintmax_t kMaxInputBytes = 64u << 20;  // 64 MiB per input file
constexpr long kMaxTimeNodes = 10000;                 // Data Program nodes (~25 ms each)
constexpr long kMaxBeamElements = 2000;               // FE beam (dense eigenproblem of 4002)
constexpr double kMaxRkgSteps = 1e8;                  // fixed steps of one RKG run
constexpr double kMaxOutputSamples = 2e6;             // samples held and written by one run

// Throws InputError(file, key, 0, ...) unless `file` is a regular file of at most
// kMaxInputBytes (a FIFO, /dev/zero or a directory would hang or exhaust the reader).
void requireInputFile(const std::string& file, const std::string& key = "");

}  // namespace lvsim
