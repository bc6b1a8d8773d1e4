#pragma once
// The run record (odeint's one observer): RunRecorder observes every integrator (CVODE, ARKODE,
// RKG, a user's own) through the Observer interface and keeps what a run file holds; the status
// of a run is made from its Solution the same way for all. io/run_output.hpp writes both to the
// run file (docs/hdf5-schema.md, "Run-file schema").
#include <Eigen/Dense>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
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

// Per-sample values of a fixed number of quantities, kept by quantity: column(j) is quantity j at
// every sample, contiguous, the layout of the run file's series, so the writer hands a column to
// HDF5 as it is. All columns live in one block (column j from j * capacity), so a sample is stored
// by one loop of stores; the block doubles when full (or not at all after reserve) and is left
// uninitialized, so that reserved room costs no memory until samples are written to it. row(k)
// gathers sample k. A moved-from SampleColumns is empty (its width kept).
class SampleColumns {
 public:
  explicit SampleColumns(std::size_t width = 0) : width_(width) {}
  SampleColumns(const SampleColumns& o);
  SampleColumns& operator=(const SampleColumns& o);
  SampleColumns(SampleColumns&& o) noexcept;
  SampleColumns& operator=(SampleColumns&& o) noexcept;
  ~SampleColumns() = default;

  std::size_t width() const { return width_; }
  std::size_t size() const { return size_; }  // samples
  bool empty() const { return size_ == 0; }
  // Quantity j (< width(), else std::out_of_range) at the size() samples.
  Eigen::Map<const Eigen::VectorXd> column(std::size_t j) const;
  Eigen::VectorXd row(std::size_t k) const;
  Eigen::VectorXd back() const { return row(size_ - 1); }
  void reserve(std::size_t samples);
  // Appends one sample; throws std::invalid_argument unless v.size() == width().
  void push_back(const Eigen::Ref<const Eigen::VectorXd>& v);

 private:
  std::size_t width_ = 0, size_ = 0, capacity_ = 0;
  std::unique_ptr<double[]> data_;  // width_ x capacity_, column-major; the first size_ of each column are set
};

// Everything a run file holds apart from statistics, status and provenance.
struct RunRecord {
  RunNames names;
  // One entry per sample, in the order received (t non-decreasing).
  std::vector<double> t;
  SampleColumns y, ydot, outputs;  // widths: states, states, outputs; ydot: the model's rhs in the sample's mode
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

  // Room for `samples` samples (simulate: the output grid's), so that the columns are not
  // regrown and copied while the run records.
  void reserve(std::size_t samples);
  // Throws std::invalid_argument if t decreases or y / the evaluated vectors have the wrong size.
  void sample(double t, const Eigen::VectorXd& y, int mode, bool is_event_sample) override;
  void step(const StepInfo& s) override { rec_.steps.push_back(s); }
  void event(const EventRecord& e) override { rec_.events.push_back(e); }

  const RunRecord& record() const { return rec_; }
  // Hands the record over without copying it (a whole flight is ~14 MB); the recorder is left
  // empty and must not record again.
  RunRecord takeRecord() { return std::move(rec_); }

 private:
  RunRecord rec_;
  RunEvalFn eval_;
  Eigen::VectorXd ydot_, out_;  // the evaluation's, reused at every sample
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
