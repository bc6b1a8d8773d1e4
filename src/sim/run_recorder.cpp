#include "lvsim/sim/run_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace lvsim {

namespace {

// The first n samples of each of `width` columns, from a block of capacity `from_cap` to one of `to_cap`.
void copyColumns(const double* from, std::size_t from_cap, std::size_t width, std::size_t n, double* to,
                 std::size_t to_cap) {
  for (std::size_t j = 0; j < width; ++j) std::copy_n(from + j * from_cap, n, to + j * to_cap);
}

}  // namespace

SampleColumns::SampleColumns(const SampleColumns& o) : width_(o.width_) {
  reserve(o.size_);
  copyColumns(o.data_.get(), o.capacity_, width_, o.size_, data_.get(), capacity_);
  size_ = o.size_;
}

SampleColumns& SampleColumns::operator=(const SampleColumns& o) {
  if (this != &o) *this = SampleColumns(o);
  return *this;
}

SampleColumns::SampleColumns(SampleColumns&& o) noexcept
    : width_(o.width_), size_(std::exchange(o.size_, 0)), capacity_(std::exchange(o.capacity_, 0)),
      data_(std::move(o.data_)) {}

SampleColumns& SampleColumns::operator=(SampleColumns&& o) noexcept {
  width_ = o.width_;
  size_ = std::exchange(o.size_, 0);
  capacity_ = std::exchange(o.capacity_, 0);
  data_ = std::move(o.data_);
  return *this;
}

Eigen::Map<const Eigen::VectorXd> SampleColumns::column(std::size_t j) const {
  if (j >= width_) throw std::out_of_range("sample columns: column " + std::to_string(j) + " of " + std::to_string(width_));
  return {data_.get() + j * capacity_, static_cast<Eigen::Index>(size_)};
}

Eigen::VectorXd SampleColumns::row(std::size_t k) const {
  if (k >= size_) throw std::out_of_range("sample columns: row " + std::to_string(k) + " of " + std::to_string(size_));
  Eigen::VectorXd v(static_cast<Eigen::Index>(width_));
  for (std::size_t j = 0; j < width_; ++j) v(static_cast<Eigen::Index>(j)) = data_[j * capacity_ + k];
  return v;
}

void SampleColumns::reserve(std::size_t samples) {
  if (samples <= capacity_) return;
  std::unique_ptr<double[]> grown(new double[width_ * samples]);  // uninitialized: untouched room costs nothing
  copyColumns(data_.get(), capacity_, width_, size_, grown.get(), samples);
  data_ = std::move(grown);
  capacity_ = samples;
}

void SampleColumns::push_back(const Eigen::Ref<const Eigen::VectorXd>& v) {
  if (static_cast<std::size_t>(v.size()) != width_)
    throw std::invalid_argument("sample columns: a sample of " + std::to_string(v.size()) + " values, not " +
                                std::to_string(width_));
  if (size_ == capacity_) reserve(std::max<std::size_t>(2 * capacity_, 16));
  double* const to = data_.get() + size_;
  for (std::size_t j = 0; j < width_; ++j) to[j * capacity_] = v(static_cast<Eigen::Index>(j));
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
