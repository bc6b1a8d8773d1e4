#pragma once
// `lvsim study stiffness` (docs/study-format.md, "Stiffness"): the frozen-time eigenvalues of the
// closed loop along the flight, tracked by mode, with the stiffness ratio; and h lambda of the
// accepted steps of CVODE runs, the points a figure draws over the stability regions of BDF and
// Adams (validation/study_report.py). The frozen point is the drift trim of `lvsim linearize`
// (sim/linear.hpp), the Jacobian the model's analytic one, the modes those of identifyModes.
#include <string>
#include <vector>

#include "lvsim/io/data_output.hpp"  // ProvenanceAttrs
#include "lvsim/model/data_program.hpp"
#include "lvsim/model/linear_analysis.hpp"
#include "lvsim/study/study.hpp"

namespace lvsim {

// Matches the eigenvalues of `next` to those of `prev` (two frozen times, or a frozen time and a
// step) by eigenvector share: with p_i the participation factors of eigenvalue i over the states
// (EigenDecomposition::participation, column i) normalized to sum 1, the share of i in j is
// s_ij = sum over states k of min(p_ki, p_kj) (in [0, 1]; 1 when the eigenvectors agree up to a
// scaling of each state; a diagonal scaling of the states leaves it unchanged). The two halves of a
// complex pair have the same p: s_ij = 0 if Im(lambda_i) Im(lambda_j) < 0 keeps them apart. The
// pairs are taken greedily, the largest remaining s_ij first (ties: lower i, then lower j).
// Returns match[i] = the eigenvalue of `next` continuing i; share[i] = its s_ij.
std::vector<int> matchModes(const EigenDecomposition& prev, const EigenDecomposition& next, std::vector<double>& share);

// Modes tracked over a sequence of decompositions: slot j is eigenvalue order[j] of the first and
// continues by matchModes from each decomposition to the next. index[k][j] is slot j's eigenvalue
// in decomposition k, share[k][j] its match share (1 at k = 0).
struct ModeTracks {
  std::vector<std::vector<int>> index;
  std::vector<std::vector<double>> share;
};
ModeTracks trackModes(const std::vector<EigenDecomposition>& d, const std::vector<int>& order);

// The rounding rule of the stiffness ratio at one frozen time (model/closed_loop.hpp,
// kEigenRoundingTol): the largest |Re| / max|lambda| among the rounding-level eigenvalues
// (|Re| <= kEigenRoundingTol max|lambda|) and the smallest -Re / max|lambda| among the kept, decaying
// ones (NaN if there are none), so the report can show the gap the rule falls in. Growing
// eigenvalues (Re > kEigenRoundingTol max|lambda|) are in neither: the ratio is over decaying ones.
struct RoundingGap {
  double max_dropped = 0, min_kept = 0;
};
RoundingGap roundingGap(const Eigen::VectorXcd& lambda);

// One frozen time: the drift trim's mode, the decomposition of the Jacobian there (the LU model,
// the CVODE path), its modes, and the stiffness ratio of both acceleration paths (LU, and the
// Appendix B cascade of RKG, the same trim state and mode).
struct FrozenEigen {
  double t = 0;
  int mode = 0;
  EigenDecomposition d;
  std::vector<Eigenmode> modes;  // modesOf(d), in d's order
  double ratio = 0, ratio_cascade = 0, lambda_max = 0;
  RoundingGap gap;
};

struct StiffnessFrozen {
  std::vector<std::string> group_names;  // ModeGroups::names
  std::vector<FrozenEigen> times;
  ModeTracks tracks;  // slots ordered at the first time as identifyModes sorts
};

// Throws InputError(study file, "times") naming the time where no trim exists.
StiffnessFrozen frozenEigen(const StudySpec& spec, const DataProgramResult& data);

// The steps of one CVODE run: per accepted step its end t, size h, order and the eigenvalues of the
// Jacobian at the step's end state and mode, placed in the frozen slots (matchModes against the
// nearest frozen time): hl[step * n + j] = h lambda of slot j; group the eigenvalue's own group.
struct StepEigen {
  std::vector<double> t, h;
  std::vector<int> order;
  std::vector<double> hl_re, hl_im, share;
  std::vector<int> group;
  long unmatched_steps = 0;  // steps without a sample at their end (ended at a root or stop time)
};

// Runs the grid's CVODE settings (every sample a step) and writes DIR/runs/<key>.steps.h5 before
// returning the run's statistics (executeStudy then stores the result: resume).
class StiffnessRunner {
 public:
  StiffnessRunner(const StudySpec& spec, const DataProgramResult& data, const StiffnessFrozen& frozen,
                  std::string runs_dir);
  StudyRunResult operator()(const StudyMethod& m) const;
  std::string stepsPath(const StudyMethod& m) const;

 private:
  const StudySpec& spec_;
  const DataProgramResult& data_;
  const StiffnessFrozen& frozen_;
  std::string dir_;
};

StepEigen readStepEigen(const std::string& path);

// The study file (temporary file + rename): /frozen, /cvode and /cvode/run_<k> (docs/study-format.md).
void writeStiffnessH5(const std::string& path, const StudySpec& spec, const StiffnessFrozen& frozen,
                      const std::vector<StudyMethod>& runs, const std::vector<StudyRunResult>& results,
                      const std::vector<StepEigen>& steps, const ProvenanceAttrs& prov);

}  // namespace lvsim
