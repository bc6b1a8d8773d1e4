#pragma once
// `lvsim compare`: the differences between two run files (schema: docs RUNFILE / src/io/run_output.*).
//
// Run B (the reference by default) is evaluated at run A's non-event sample times inside the common
// time range. Interpolation is segment-wise: B's trajectory is cut at its event pairs (the
// before/after samples at one t, both flagged in is_event_sample), so it never bridges a
// discontinuity; a time that is exactly B's event time takes the after-event segment
// (right-continuous). Inside a segment: cubic Hermite from B's `ddt_<name>` where present, else linear.
//
// Definitions over the N common samples t_i, e_i = a(t_i) - b(t_i), ref = the reference run (b or a)
// at t_i:
//   max_abs      = max_i |e_i|,                    t_max = the t_i where it occurs (first one)
//   peak         = max_i |ref(t_i)|
//   max_rel_peak = max_abs / peak                  (0 if max_abs = 0, inf if only peak = 0)
//   rms          = sqrt(sum_i e_i^2 / N)
//   scd          = -log10(max_rel_peak)            (significant correct digits, as in the Bari IVP
//                                                   test set but relative to the peak; inf if exact)
// A NaN anywhere in a variable makes its metrics NaN (so a tolerance check fails).
//
// Events are matched within a kind (by flag_meanings name) as mutual nearest neighbours in time: a of
// A and b of B pair when b is the nearest B event of that kind to a and a the nearest A event to b.
// The rest are reported as unmatched. dt = t_a - t_b.
#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

#include "lvsim/io/data_output.hpp"  // ProvenanceAttrs

namespace lvsim {

struct CompareOptions {
  std::vector<std::string> variables;  // empty: every float64 /trajectory dataset present in both,
                                       // except time, ddt_*, flags (flag_values) and gimbal_mode
  double t_min = -std::numeric_limits<double>::infinity();
  double t_max = std::numeric_limits<double>::infinity();
  std::string reference = "b";  // "b" | "a": whose peak normalises the errors
  double exclude_events = 0.0;  // > 0: drop samples with |t - t_event| <= this, events of either run
  bool allow_failed = false;    // false: a run whose root `status` is not "ok" is an InputError
};

struct VariableError {
  std::string name, units;
  double max_abs = 0, max_rel_peak = 0, rms = 0, t_max = 0, scd = 0, peak = 0;
};

struct EventDiff {
  std::string kind;
  double t_a = 0, t_b = 0, dt = 0;  // dt = t_a - t_b
};

struct UnmatchedEvent {
  std::string kind;
  char run = 'a';  // 'a' or 'b'
  double t = 0;
};

struct CompareResult {
  std::string file_a, file_b, reference;
  std::vector<VariableError> variables;
  std::vector<EventDiff> events;
  std::vector<UnmatchedEvent> unmatched;
  double t_start = 0, t_end = 0;  // the common time range actually compared
  std::size_t n_samples = 0;      // common samples used (after exclusions)
  double exclude_events = 0;
};

// Throws InputError (one line naming file and dataset) for a missing group/dataset, mismatched
// lengths or units, a time axis that decreases or repeats outside event pairs, runs that do not
// overlap, or options that leave no sample.
CompareResult compareRuns(const std::string& a, const std::string& b, const CompareOptions& opt = {});

// One rectangular table: record (variable | event | unmatched_a | unmatched_b), name, units, the
// variable metrics, t_a, t_b, dt; cells that do not apply are empty. Throws OutputError.
void writeCompareCsv(const std::string& path, const CompareResult& r);
// Groups /variables (scale `variable`, attribute `names`, `units_list`; one series per metric),
// /events (scale `event`, attribute `kinds`; t_a, t_b, dt) and /unmatched (scale `unmatched`;
// attribute `kinds`; t, run = 0 for A, 1 for B); root attributes file_a, file_b, reference,
// t_start, t_end, n_samples, exclude_events, plus `prov` verbatim. Throws OutputError.
void writeCompareH5(const std::string& path, const CompareResult& r, const ProvenanceAttrs& prov = {});
// The human-readable table (stdout).
void printCompareTable(std::ostream& os, const CompareResult& r);

}  // namespace lvsim
