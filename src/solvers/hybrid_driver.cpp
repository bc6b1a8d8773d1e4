#include "solvers/hybrid_driver.hpp"

#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <sstream>

namespace lvsim {

namespace {

void validateDriver(const DriverOptions& d) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("driver options: " + what); };
  if (!std::isfinite(d.t0) || !std::isfinite(d.t_final) || !(d.t_final > d.t0)) {
    bad("need finite t0 < t_final");
  }
  if (!std::isfinite(d.dt_out)) bad("dt_out must be finite");
  if (d.chatter_max_events < 1 || !(d.chatter_window > 0)) {
    bad("chatter_max_events must be >= 1 and chatter_window > 0");
  }
  if (d.max_switches_per_instant < 1) bad("max_switches_per_instant must be >= 1");
}

// Output times: t0, t0 + k dt_out (computed, not accumulated), t_final.
std::vector<double> outputTimes(const DriverOptions& d) {
  std::vector<double> out{d.t0};
  if (d.dt_out > 0) {
    for (long k = 1;; ++k) {
      const double t = d.t0 + static_cast<double>(k) * d.dt_out;
      if (t >= d.t_final - 1e-9 * d.dt_out) break;
      out.push_back(t);
    }
  }
  out.push_back(d.t_final);
  return out;
}

class Run {
 public:
  Run(HybridOde& model, const CvodeOptions& opt, const DriverOptions& drv, Observer* obs)
      : model_(model), opt_(opt), drv_(drv), obs_(obs), out_(outputTimes(drv)) {}

  HybridResult go(const Eigen::VectorXd& y0);

 private:
  // Time fuzz near an event (CVODE's root tolerance 100 U (|t| + |h|)): output times closer than
  // this to an event are merged into its samples (the CV_TOO_CLOSE pitfall).
  double fuzz(double t) const {
    const double h = integ_ ? std::abs(integ_->lastStep()) : 0.0;
    return 100 * std::numeric_limits<double>::epsilon() * (std::abs(t) + h);
  }
  void emit(double t, const Eigen::VectorXd& y, int mode, bool is_event);
  void emitGridThrough(double t, const Eigen::VectorXd& y_at_t);
  void emitGridBefore(double t);
  void skipGridNear(double t);
  void reportStep();
  std::vector<EventRecord> settle(double t, Eigen::VectorXd& y);
  void publish(double t, const Eigen::VectorXd& y_pre, int mode_pre,
               const std::vector<EventRecord>& evs, const Eigen::VectorXd& y_post);
  void record(const EventRecord& ev);
  bool handleRoot(double t, const Eigen::VectorXd& y_root);
  void atStopTime(double t, const Eigen::VectorXd& y_stop);
  void restart(double t, const Eigen::VectorXd& y);
  void closeSegment();
  SolverFailure fail(double t, const std::string& flag, const std::string& detail) const;

  HybridOde& model_;
  const CvodeOptions& opt_;
  const DriverOptions& drv_;
  Observer* obs_;
  std::vector<double> out_;
  size_t next_out_ = 0;
  std::vector<double> stops_;  // breakpoints (unless ignored), then t_final
  size_t next_stop_ = 0;
  std::unique_ptr<CvodeIntegrator> integ_;
  bool segment_open_ = false, done_ = false;
  long last_nst_ = 0;
  CvodeIntegrator::StepCounters closed_;  // totals of the closed segments, for reportStep
  size_t closed_totals_for_ = static_cast<size_t>(-1);  // segment count closed_ was computed at
  double t_cur_ = 0, t_last_sample_ = -std::numeric_limits<double>::infinity();
  Eigen::VectorXd y_cur_;
  std::deque<double> recent_events_;
  HybridResult res_;
};

SolverFailure Run::fail(double t, const std::string& flag, const std::string& detail) const {
  return integ_ ? integ_->failure(flag, detail, t) : SolverFailure(flag, t, {}, detail);
}

void Run::emit(double t, const Eigen::VectorXd& y, int mode, bool is_event) {
  t_last_sample_ = t;
  if (integ_) integ_->resetWorkCounter();
  if (obs_) obs_->sample(t, y, mode, is_event);
}

// Grid points up to and including t, interpolated within the last step (exactly y at t).
void Run::emitGridThrough(double t, const Eigen::VectorXd& y_at_t) {
  Eigen::VectorXd y;
  for (; next_out_ < out_.size() && out_[next_out_] <= t; ++next_out_) {
    const double tg = out_[next_out_];
    if (tg <= t_last_sample_) continue;
    if (tg == t) {
      emit(t, y_at_t, model_.mode(), false);
    } else {
      integ_->interpolate(tg, y);
      emit(tg, y, model_.mode(), false);
    }
  }
}

// Grid points before an event at t, outside its fuzz (those inside merge with the event samples).
void Run::emitGridBefore(double t) {
  const double t_lim = t - fuzz(t);
  Eigen::VectorXd y;
  for (; next_out_ < out_.size() && out_[next_out_] < t_lim; ++next_out_) {
    const double tg = out_[next_out_];
    if (tg <= t_last_sample_) continue;
    integ_->interpolate(tg, y);
    emit(tg, y, model_.mode(), false);
  }
}

void Run::skipGridNear(double t) {
  const double t_lim = t + fuzz(t);
  while (next_out_ < out_.size() && out_[next_out_] <= t_lim) ++next_out_;
}

void Run::reportStep() {
  const long nst = integ_->numSteps();
  if (nst == last_nst_) return;
  last_nst_ = nst;
  if (!obs_) return;
  // Cumulative counts: the closed segments' totals (refreshed when a segment closes) plus this one's.
  if (closed_totals_for_ != res_.stats.segments.size()) {
    const auto total = [&](const char* k) {
      auto it = res_.stats.total.find(k);
      return it == res_.stats.total.end() ? 0L : static_cast<long>(it->second);
    };
    closed_ = {total("steps"), total("rhs_evals"), total("rhs_evals_ls"), total("jac_evals"), total("err_test_fails"),
               total("nonlin_conv_fails"), 0, 0};
    closed_totals_for_ = res_.stats.segments.size();
  }
  const CvodeIntegrator::StepCounters seg = integ_->stepCounters();
  StepInfo s;
  s.t = integ_->currentTime();
  s.h = seg.h;
  s.order = seg.order;
  s.mode = model_.mode();
  s.segment = static_cast<int>(res_.stats.segments.size());
  s.steps = closed_.steps + seg.steps;
  s.rhs_evals = closed_.rhs_evals + seg.rhs_evals;
  s.rhs_evals_ls = closed_.rhs_evals_ls + seg.rhs_evals_ls;
  s.jac_evals = closed_.jac_evals + seg.jac_evals;
  s.err_test_fails = closed_.err_test_fails + seg.err_test_fails;
  s.nonlin_conv_fails = closed_.nonlin_conv_fails + seg.nonlin_conv_fails;
  obs_->step(s);
}

// The mode-exit re-check after a switch (SciML #3222): chained switches at one instant, bounded.
std::vector<EventRecord> Run::settle(double t, Eigen::VectorXd& y) {
  std::vector<EventRecord> evs;
  for (;;) {
    EventRecord ev;
    const Eigen::VectorXd y_before = y;
    const int mode_before = model_.mode();
    if (!model_.checkModeExit(t, y, ev)) return evs;
    if (static_cast<int>(evs.size()) >= drv_.max_switches_per_instant) {
      std::ostringstream os;
      os << "chattering: more than " << drv_.max_switches_per_instant
         << " mode switches at one instant (last: " << ev.kind << ", mode " << mode_before << " -> "
         << model_.mode() << ")";
      throw fail(t, "chattering", os.str());
    }
    ev.t = t;
    ev.witness = -1;
    ev.direction = 0;
    ev.mode_before = mode_before;
    ev.mode_after = model_.mode();
    ev.y_before = y_before;
    ev.y_after = y;
    evs.push_back(ev);
  }
}

void Run::record(const EventRecord& ev) {
  res_.events.push_back(ev);
  if (obs_) obs_->event(ev);
  if (ev.kind == "breakpoint") return;
  recent_events_.push_back(ev.t);
  while (recent_events_.front() < ev.t - drv_.chatter_window) recent_events_.pop_front();
  if (static_cast<int>(recent_events_.size()) > drv_.chatter_max_events) {
    std::ostringstream os;
    os << "chattering: " << recent_events_.size() << " state events within " << drv_.chatter_window
       << " s (limit " << drv_.chatter_max_events << "; last: " << ev.kind << ")";
    throw fail(ev.t, "chattering", os.str());
  }
}

// Pre-event sample (old mode), the events, post-event sample (new mode), all at t.
void Run::publish(double t, const Eigen::VectorXd& y_pre, int mode_pre,
                  const std::vector<EventRecord>& evs, const Eigen::VectorXd& y_post) {
  emit(t, y_pre, mode_pre, true);
  for (const auto& ev : evs) record(ev);
  emit(t, y_post, model_.mode(), true);
}

bool Run::handleRoot(double t, const Eigen::VectorXd& y_root) {
  emitGridBefore(t);
  const std::vector<int> found = integ_->rootsFound();
  const int mode_before = model_.mode();
  for (int i = 0; i < static_cast<int>(found.size()); ++i) {
    if (found[i] == 0) continue;
    EventRecord ev;
    Eigen::VectorXd y = y_root;
    if (!model_.handleWitness(t, y, i, found[i], ev)) continue;
    ev.t = t;
    ev.witness = i;
    ev.direction = found[i];
    ev.mode_before = mode_before;
    ev.mode_after = model_.mode();
    ev.y_before = y_root;
    ev.y_after = y;
    std::vector<EventRecord> evs{ev};
    for (auto& e : settle(t, y)) evs.push_back(e);
    skipGridNear(t);
    publish(t, y_root, mode_before, evs, y);
    restart(t, y);
    return true;
  }
  return false;  // the crossing causes no event: CVODE just continues
}

void Run::atStopTime(double t, const Eigen::VectorXd& y_stop) {
  ++next_stop_;
  emitGridBefore(t);
  skipGridNear(t);
  if (next_stop_ == stops_.size()) {  // t_final
    emit(t, y_stop, model_.mode(), false);
    closeSegment();
    done_ = true;
    return;
  }
  EventRecord bp;
  bp.t = t;
  bp.kind = "breakpoint";
  bp.mode_before = bp.mode_after = model_.mode();
  bp.y_before = bp.y_after = y_stop;
  Eigen::VectorXd y = y_stop;
  const int mode_before = model_.mode();
  std::vector<EventRecord> evs{bp};
  for (auto& e : settle(t, y)) evs.push_back(e);
  if (evs.size() == 1) {
    emit(t, y_stop, mode_before, false);
    record(bp);
  } else {
    publish(t, y_stop, mode_before, evs, y);
  }
  if (opt_.breakpoints == BreakpointPolicy::reinit || evs.size() > 1) {
    restart(t, y);
  } else {
    integ_->setStopTime(stops_[next_stop_]);
  }
}

// New segment at t (after an event or a breakpoint). Stops within the fuzz of t merge with it.
void Run::restart(double t, const Eigen::VectorXd& y) {
  closeSegment();
  y_cur_ = y;
  const double tol = fuzz(t);
  if (t >= drv_.t_final - tol) {
    done_ = true;
    return;
  }
  while (stops_[next_stop_] <= t + tol) ++next_stop_;
  model_.beginSegment(t);
  integ_->reinit(t, y);
  integ_->setStopTime(stops_[next_stop_]);
  segment_open_ = true;
  last_nst_ = 0;
}

void Run::closeSegment() {
  if (!segment_open_) return;
  res_.stats.addSegment(integ_->segmentStats());
  segment_open_ = false;
}

HybridResult Run::go(const Eigen::VectorXd& y0) {
  const double t0 = drv_.t0;
  if (opt_.breakpoints != BreakpointPolicy::ignore) {
    for (double b : model_.breakpoints(t0, drv_.t_final)) {
      if (b > t0 && b < drv_.t_final && (stops_.empty() || b > stops_.back())) stops_.push_back(b);
    }
  }
  stops_.push_back(drv_.t_final);
  t_cur_ = t0;
  y_cur_ = y0;
  try {
    Eigen::VectorXd y = y0;
    const int mode0 = model_.mode();
    const auto evs = settle(t0, y);
    model_.beginSegment(t0);
    integ_ = std::make_unique<CvodeIntegrator>(model_, opt_, t0, y);
    segment_open_ = true;
    integ_->setStopTime(stops_[0]);
    if (evs.empty()) {
      emit(t0, y, mode0, false);
    } else {
      publish(t0, y0, mode0, evs, y);
    }
    next_out_ = 1;
    y_cur_ = y;
    while (!done_) {
      Eigen::VectorXd yr;
      double t = t_cur_;
      const CvodeReturn r = integ_->step(stops_[next_stop_], t, yr);
      t_cur_ = t;
      y_cur_ = yr;
      reportStep();
      integ_->checkWork();
      if (r == CvodeReturn::root && handleRoot(t, yr)) continue;
      if (r == CvodeReturn::tstop) {
        atStopTime(t, yr);
        continue;
      }
      emitGridThrough(t, yr);
      if (r == CvodeReturn::step && drv_.sample_steps && t > t_last_sample_) {
        emit(t, yr, model_.mode(), false);
      }
    }
  } catch (const SolverFailure& f) {
    closeSegment();
    res_.status = RunStatus::failed;
    res_.message = f.what();
    res_.failure = f;
  }
  res_.t_end = t_cur_;
  res_.y_end = y_cur_;
  res_.mode_end = model_.mode();
  return res_;
}

}  // namespace

HybridResult runHybridCvode(HybridOde& model, const Eigen::VectorXd& y0, const CvodeOptions& opt,
                            const DriverOptions& drv, Observer* observer) {
  validateOptions(opt, model);
  validateDriver(drv);
  if (y0.size() != model.size()) {
    throw std::invalid_argument("initial state has " + std::to_string(y0.size()) +
                                " entries, the model has " + std::to_string(model.size()));
  }
  return Run(model, opt, drv, observer).go(y0);
}

}  // namespace lvsim
