#include "lvsim/sim/run_recorder.hpp"

#include <cmath>
#include <stdexcept>

namespace lvsim {

Eigen::VectorXd SampleColumns::row(std::size_t k) const {
  if (k >= size_) throw std::out_of_range("sample columns: row " + std::to_string(k) + " of " + std::to_string(size_));
  Eigen::VectorXd v(static_cast<Eigen::Index>(cols_.size()));
  for (std::size_t j = 0; j < cols_.size(); ++j) v(static_cast<Eigen::Index>(j)) = cols_[j][k];
  return v;
}

void SampleColumns::reserve(std::size_t samples) {
  for (auto& c : cols_) c.reserve(samples);
}

void SampleColumns::push_back(const Eigen::Ref<const Eigen::VectorXd>& v) {
  if (static_cast<std::size_t>(v.size()) != cols_.size())
    throw std::invalid_argument("sample columns: a sample of " + std::to_string(v.size()) + " values, not " +
                                std::to_string(cols_.size()));
  for (std::size_t j = 0; j < cols_.size(); ++j) cols_[j].push_back(v(static_cast<Eigen::Index>(j)));
  ++size_;
}

RunRecorder::RunRecorder(RunNames names, RunEvalFn eval, RunEigenFn eigen, double eigen_dt)
    : eval_(std::move(eval)), eigen_(std::move(eigen)) {
  if (names.state_units.size() != names.state_names.size() || names.output_units.size() != names.output_names.size())
    throw std::invalid_argument("run recorder: names and units differ in number");
  if (!eval_) throw std::invalid_argument("run recorder: no evaluation function");
  if (!(eigen_dt >= 0) || !std::isfinite(eigen_dt))
    throw std::invalid_argument("run recorder: eigen_dt must be finite and >= 0");
  if (eigen_dt > 0 && !eigen_) throw std::invalid_argument("run recorder: eigen_dt > 0 needs an eigenvalue function");
  const std::size_t ns = names.state_names.size(), no = names.output_names.size();
  rec_.y = rec_.ydot = SampleColumns(ns);
  rec_.outputs = SampleColumns(no);
  ydot_.resize(static_cast<Eigen::Index>(ns));
  out_.resize(static_cast<Eigen::Index>(no));
  rec_.names = std::move(names);
  rec_.eigen_dt = eigen_dt;
}

void RunRecorder::reserve(std::size_t samples) {
  rec_.t.reserve(samples);
  rec_.y.reserve(samples);
  rec_.ydot.reserve(samples);
  rec_.outputs.reserve(samples);
  rec_.mode.reserve(samples);
  rec_.is_event.reserve(samples);
}

void RunRecorder::sample(double t, const Eigen::VectorXd& y, int mode, bool is_event_sample) {
  const auto ns = static_cast<Eigen::Index>(rec_.names.state_names.size());
  const auto no = static_cast<Eigen::Index>(rec_.names.output_names.size());
  const bool first = rec_.t.empty();
  if (!first && t < rec_.t.back())
    throw std::invalid_argument("run recorder: sample time " + std::to_string(t) + " before the previous one");
  if (y.size() != ns) throw std::invalid_argument("run recorder: state of size " + std::to_string(y.size()));
  eval_(t, y, mode, ydot_, out_);
  if (ydot_.size() != ns || out_.size() != no)
    throw std::invalid_argument("run recorder: evaluation returned vectors of the wrong size");
  rec_.t.push_back(t);
  rec_.y.push_back(y);
  rec_.ydot.push_back(ydot_);
  rec_.outputs.push_back(out_);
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
