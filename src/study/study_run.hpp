#pragma once
// The runs of a study. This file is the ONE place where a study builds a problem from its case
// (buildCaseProblem, on a Data Program computed once per study) and runs it (sim/simulate.hpp).
// It also computes and checks the study's reference (docs/study-format.md, "Reference").
#include <map>
#include <string>
#include <vector>

#include "lvsim/io/data_output.hpp"  // ProvenanceAttrs
#include "lvsim/io/run_output.hpp"   // RunRecord, RunStatusInfo
#include "lvsim/model/data_program.hpp"
#include "lvsim/study/study.hpp"

namespace lvsim {

// The case of one run: the study's base case with the setting applied; `peaks` (the first pass's,
// per state) scale the atol of AtolPolicy::scaled (empty: scalar atol only).
RunCase studyCase(const StudySpec& spec, const StudyMethod& m, const std::vector<double>& peaks);

struct SimulatedRun {
  RunRecord record;
  SolverStats stats;
  RunStatusInfo status;
  double cpu_s = 0;  // thread CPU time of the integration (model build excluded)
};

// Builds the model of `c` on the shared Data Program and integrates it (`also`, if given, observes
// the run beside the recorder). Solver failures are results (status.ok = false); input errors throw
// InputError.
SimulatedRun simulate(const RunCase& c, const DataProgramResult& data, Observer* also = nullptr);

// The costs a study keeps of a run: steps, rhs_evals, rhs_evals_ls, jac_evals, lin_setups,
// err_test_fails, nonlin_conv_fails, root_evals (CVODE's totals, 0 if absent), rhs_total, events
// and segments.
StatMap runCosts(const SimulatedRun& r);

// The first pass and the two reference solutions, written to DIR/reference/{pass1,a,b}.h5 (kept
// and reused when present: resume), and their summary. Throws InputError naming the study file and
// `reference` if a reference run fails.
ReferenceSummary prepareReference(const StudySpec& spec, const DataProgramResult& data, const std::string& dir,
                                  const ProvenanceAttrs& prov);

// Throws InputError(study file, "reference.resolve") if the two solutions disagree by more than
// resolve / 10 (max relative-to-peak over every state).
void checkReference(const StudySpec& spec, const ReferenceSummary& ref);

// One run of the grid against the reference (its trajectory goes through a scratch run file in
// `scratch_dir`, compared with lvsim compare's metrics, then removed).
class StudyRunner {
 public:
  StudyRunner(const StudySpec& spec, const DataProgramResult& data, const ReferenceSummary& ref,
              std::string scratch_dir);
  StudyRunResult operator()(const StudyMethod& m) const;

 private:
  const StudySpec& spec_;
  const DataProgramResult& data_;
  const ReferenceSummary& ref_;
  std::string scratch_;
};

}  // namespace lvsim
