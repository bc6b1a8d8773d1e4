#pragma once
// The run record (odeint's one observer): RunRecorder observes every integrator (CVODE, ARKODE,
// RKG, a user's own) through the Observer interface and keeps what a run file holds; the status
// of a run is made from its Solution the same way for all. io/run_output.hpp writes both to the
// run file (docs/hdf5-schema.md, "Run-file schema").
#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "lvsim/model/closed_loop.hpp"
#include "lvsim/model/hybrid_system.hpp"
#include "lvsim/sim/integrator.hpp"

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

  const RunRecord& record() const { return rec_; }

 private:
  RunRecord rec_;
  RunEvalFn eval_;
  RunEigenFn eigen_;
  double t_first_ = 0;
  double t_eig_next_ = 0;  // next eigenvalue time (valid once a sample was taken)
};

// The recorder of the closed-loop vehicle: its names and units, rhs and outputs per sample, and
// Jacobian eigenvalues every eigen_dt (0: none). The model must outlive the recorder.
RunRecorder makeRecorder(ClosedLoopVehicle& model, double eigen_dt);

struct RunStatusInfo {
  bool ok = true;
  std::string integrator;    // "cvode-bdf" | "cvode-adams" | "arkode:TABLE" | "rkg" | a registered name
  std::string message;       // one line; required if !ok, ignored if ok
  std::string failure_flag;  // e.g. "CV_CONV_FAILURE", "chattering" (failed runs)
  double failure_time = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::pair<std::string, double>> worst;  // largest weighted local errors (state, value)
  // Model choices written on the root as well (they are also in /config).
  std::string variant, impact_law, stop_rule;
};

// Status, flag, time and worst components of a Solution (the same for every integrator).
RunStatusInfo statusOf(const Solution& s, const std::string& integrator);

}  // namespace lvsim
