#pragma once
// The run recorder and the run file (`lvsim run CASE.toml -o run.h5`). One RunRecorder observes
// every integrator path (CVODE through the Observer interface, RKG through its std::function
// callbacks); writeRunH5 writes what it recorded in the layout of docs/hdf5-schema.md
// ("Run-file schema"), the same for CVODE and RKG.
#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "io/data_output.hpp"
#include "model/hybrid_system.hpp"
#include "solvers/hybrid_driver.hpp"
#include "solvers/rkg.hpp"
#include "solvers/solver_stats.hpp"

namespace lvsim {

// Names and units of the model's states and outputs (ClosedLoopVehicle::stateNames/stateUnits,
// outputNames/outputUnits). The outputs normally begin with the states.
struct RunNames {
  std::vector<std::string> state_names, state_units;
  std::vector<std::string> output_names, output_units;
};

// Jacobian eigenvalues at one sample.
struct EigenSample {
  double t = 0;
  Eigen::VectorXcd lambda;
};

// Everything a run file holds apart from statistics, status and provenance.
struct RunRecord {
  RunNames names;
  // One entry per sample, in the order received (t non-decreasing).
  std::vector<double> t;
  std::vector<Eigen::VectorXd> y, ydot, outputs;  // ydot: the model's rhs in the sample's mode
  std::vector<int> mode;
  std::vector<std::int8_t> is_event;
  std::vector<StepInfo> steps;
  std::vector<EventRecord> events;
  double eigen_dt = 0;  // > 0: /diagnostics is written (rows in `eigen`)
  std::vector<EigenSample> eigen;
};

// ydot = rhs and outputs of the model at (t, y) in `mode`; the caller sets the model's mode, calls
// rhs and outputs and restores the mode.
using RunEvalFn = std::function<void(double t, const Eigen::VectorXd& y, int mode, Eigen::VectorXd& ydot,
                                     Eigen::VectorXd& outputs)>;
// Eigenvalues of the Jacobian of `mode` at (t, y).
using RunEigenFn = std::function<Eigen::VectorXcd(double t, const Eigen::VectorXd& y, int mode)>;

class RunRecorder : public Observer {
 public:
  // Eigenvalues are taken at the first sample at or after each time t_first + k eigen_dt (t_first:
  // the first sample's time); eigen_dt = 0 records none. Throws std::invalid_argument on names and
  // units of different lengths, a missing eval, or eigen_dt > 0 without eigen (or eigen_dt < 0).
  RunRecorder(RunNames names, RunEvalFn eval, RunEigenFn eigen = {}, double eigen_dt = 0);

  // Throws std::invalid_argument if t decreases or y / the evaluated vectors have the wrong size.
  void sample(double t, const Eigen::VectorXd& y, int mode, bool is_event_sample) override;
  void step(const StepInfo& s) override { rec_.steps.push_back(s); }
  void event(const EventRecord& e) override { rec_.events.push_back(e); }

  // Adapters for runRkg; they refer to this recorder, which must outlive them.
  RkgSampleFn rkgSampleFn();
  RkgEventFn rkgEventFn();

  const RunRecord& record() const { return rec_; }

 private:
  RunRecord rec_;
  RunEvalFn eval_;
  RunEigenFn eigen_;
  double t_first_ = 0;
  double t_eig_next_ = 0;  // next eigenvalue time (valid once a sample was taken)
};

struct RunStatusInfo {
  bool ok = true;
  std::string integrator;    // "cvode-bdf" | "cvode-adams" | "rkg"
  std::string message;       // one line; required if !ok, ignored if ok
  std::string failure_flag;  // e.g. "CV_CONV_FAILURE", "chattering" (failed runs)
  double failure_time = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::pair<std::string, double>> worst;  // largest weighted local errors (state, value)
  // Model choices written on the root as well (they are also in /config).
  std::string variant, impact_law, stop_rule;
};

// Max |Re| / min |Re| over the eigenvalues with Re < -kEigenRoundingTol max|lambda| (0 if there are
// none): the definition of ClosedLoopVehicle::linearize.
double stiffnessRatio(const Eigen::VectorXcd& lambda);

// Units of the time derivative of a quantity in `units`: "rad" -> "rad/s", "rad s" -> "rad",
// "m/s" -> "m/s^2", "1" -> "1/s".
std::string perSecond(const std::string& units);

// Writes the run file (temporary file + rename: `path` never holds a partial file). A failed run
// is written the same way with status "failed". Throws OutputError on an inconsistent record or
// status (sizes, unknown event kind or integrator, a failed status without message) or a write
// failure.
void writeRunH5(const std::string& path, const RunRecord& rec, const SolverStats& stats, const RunStatusInfo& status,
                const std::map<std::string, std::string>& config_attrs, const ProvenanceAttrs& prov);

}  // namespace lvsim
