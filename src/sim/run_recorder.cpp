#include "lvsim/sim/run_recorder.hpp"

#include <cmath>
#include <stdexcept>

namespace lvsim {

RunRecorder::RunRecorder(RunNames names, RunEvalFn eval, RunEigenFn eigen, double eigen_dt)
    : eval_(std::move(eval)), eigen_(std::move(eigen)) {
  if (names.state_units.size() != names.state_names.size() || names.output_units.size() != names.output_names.size())
    throw std::invalid_argument("run recorder: names and units differ in number");
  if (!eval_) throw std::invalid_argument("run recorder: no evaluation function");
  if (!(eigen_dt >= 0) || !std::isfinite(eigen_dt))
    throw std::invalid_argument("run recorder: eigen_dt must be finite and >= 0");
  if (eigen_dt > 0 && !eigen_) throw std::invalid_argument("run recorder: eigen_dt > 0 needs an eigenvalue function");
  rec_.names = std::move(names);
  rec_.eigen_dt = eigen_dt;
}

void RunRecorder::sample(double t, const Eigen::VectorXd& y, int mode, bool is_event_sample) {
  const auto ns = static_cast<Eigen::Index>(rec_.names.state_names.size());
  const auto no = static_cast<Eigen::Index>(rec_.names.output_names.size());
  const bool first = rec_.t.empty();
  if (!first && t < rec_.t.back())
    throw std::invalid_argument("run recorder: sample time " + std::to_string(t) + " before the previous one");
  if (y.size() != ns) throw std::invalid_argument("run recorder: state of size " + std::to_string(y.size()));
  Eigen::VectorXd ydot(ns), out(no);
  eval_(t, y, mode, ydot, out);
  if (ydot.size() != ns || out.size() != no)
    throw std::invalid_argument("run recorder: evaluation returned vectors of the wrong size");
  rec_.t.push_back(t);
  rec_.y.push_back(y);
  rec_.ydot.push_back(std::move(ydot));
  rec_.outputs.push_back(std::move(out));
  rec_.mode.push_back(mode);
  rec_.is_event.push_back(is_event_sample ? 1 : 0);
  if (rec_.eigen_dt <= 0) return;
  if (first) t_first_ = t_eig_next_ = t;
  // Grid times computed by the integrators as t0 + k dt may differ from ours by rounding.
  const double fuzz = 1e-9 * rec_.eigen_dt;
  if (t < t_eig_next_ - fuzz) return;
  rec_.eigen.push_back({t, eigen_(t, y, mode)});
  t_eig_next_ = t_first_ + (std::floor((t - t_first_ + fuzz) / rec_.eigen_dt) + 1) * rec_.eigen_dt;
}

RunRecorder makeRecorder(ClosedLoopVehicle& model, double eigen_dt) {
  RunNames names{model.stateNames(), model.stateUnits(), model.outputNames(), model.outputUnits()};
  // The model is evaluated in the sample's mode, then put back (the integrator owns the mode).
  // One evaluation gives the rhs and the outputs.
  auto eval = [&model](double t, const Eigen::VectorXd& y, int mode, Eigen::VectorXd& ydot, Eigen::VectorXd& out) {
    const int keep = model.mode();
    model.setMode(mode);
    ydot.resize(model.size());
    out = model.outputs(t, y.data(), ydot.data()).values();
    model.setMode(keep);
  };
  auto eigen = [&model](double t, const Eigen::VectorXd& y, int mode) {
    const int keep = model.mode();
    model.setMode(mode);
    Eigen::VectorXcd lambda = model.linearize(t, y.data()).eigenvalues;
    model.setMode(keep);
    return lambda;
  };
  return RunRecorder(names, eval, eigen, eigen_dt);
}

RunStatusInfo statusOf(const Solution& s, const std::string& integrator) {
  RunStatusInfo st;
  st.integrator = integrator;
  st.ok = s.status == RunStatus::ok;
  st.message = s.message;
  if (s.failure) {
    st.failure_flag = s.failure->flag();
    st.failure_time = s.failure->t();
    for (const WeightedError& w : s.failure->worst()) st.worst.emplace_back(w.name, w.value);
  }
  return st;
}

}  // namespace lvsim
