#include "lvsim/solvers/hybrid_driver.hpp"

#include <cmath>
#include <limits>
#include <memory>

namespace lvsim {

const char* toString(BreakpointPolicy p) {
  switch (p) {
    case BreakpointPolicy::ignore: return "ignore";
    case BreakpointPolicy::stop: return "stop";
    case BreakpointPolicy::reinit: return "reinit";
  }
  return "?";
}

EventGuard guardOf(const DriverOptions& d) {
  return {d.max_switches_per_instant, d.chatter_max_events, d.chatter_window};
}

void validateDriver(const DriverOptions& d) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("driver options: " + what); };
  if (!std::isfinite(d.t0) || !std::isfinite(d.t_final) || !(d.t_final > d.t0)) {
    bad("need finite t0 < t_final");
  }
  if (!std::isfinite(d.dt_out)) bad("dt_out must be finite");
  validateGuard(guardOf(d));
}

namespace {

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

// CVODE behind the driver's stepper interface (CvodeIntegrator itself stays a plain wrapper).
class CvodeStepper : public AdaptiveStepper {
 public:
  CvodeStepper(HybridOde& model, const CvodeOptions& opt, double t0, const Eigen::VectorXd& y0)
      : c_(model, opt, t0, y0) {}
  void reinit(double t, const Eigen::VectorXd& y) override { c_.reinit(t, y); }
  void setStopTime(double tstop) override { c_.setStopTime(tstop); }
  StepReturn step(double tout, double& t, Eigen::VectorXd& y) override {
    switch (c_.step(tout, t, y)) {
      case CvodeReturn::root: return StepReturn::root;
      case CvodeReturn::tstop: return StepReturn::tstop;
      case CvodeReturn::step: break;
    }
    return StepReturn::step;
  }
  void checkWork() const override { c_.checkWork(); }
  void resetWorkCounter() override { c_.resetWorkCounter(); }
  void interpolate(double t, Eigen::VectorXd& y) const override { c_.interpolate(t, y); }
  std::vector<int> rootsFound() const override { return c_.rootsFound(); }
  long numSteps() const override { return c_.numSteps(); }
  double currentTime() const override { return c_.currentTime(); }
  double lastStep() const override { return c_.lastStep(); }
  StatMap segmentStats() const override { return c_.segmentStats(); }
  StepCounters stepCounters() const override { return c_.stepCounters(); }
  SolverFailure failure(const std::string& flag, const std::string& detail, double t) const override {
    return c_.failure(flag, detail, t);
  }

 private:
  CvodeIntegrator c_;
};

class Run {
 public:
  Run(HybridOde& model, const StepperFactory& make, BreakpointPolicy bp, const DriverOptions& drv, Observer* obs)
      : model_(model), make_(make), bp_(bp), drv_(drv), obs_(obs), out_(outputTimes(drv)),
        core_(model, guardOf(drv), [this](double t, const std::string& f, const std::string& d) {
          return fail(t, f, d);
        }) {}

  HybridResult go(const Eigen::VectorXd& y0);

 private:
  // Time fuzz near an event (the root tolerance 100 U (|t| + |h|) of CVODE and ARKODE): output
  // times closer than this to an event are merged into its samples (the CV_TOO_CLOSE pitfall).
  double fuzz(double t) const {
    const double h = integ_ ? std::abs(integ_->lastStep()) : 0.0;
    return 100 * std::numeric_limits<double>::epsilon() * (std::abs(t) + h);
  }
  void emit(double t, const Eigen::VectorXd& y, int mode, bool is_event);
  void emitGridThrough(double t, const Eigen::VectorXd& y_at_t);
  void emitGridBefore(double t);
  void skipGridNear(double t);
  void reportStep();
  void publish(double t, const Eigen::VectorXd& y_pre, int mode_pre, const std::vector<EventRecord>& evs,
               const Eigen::VectorXd& y_post);
  void record(const EventRecord& ev);
  bool handleRoot(double t, const Eigen::VectorXd& y_root);
  void atStopTime(double t, const Eigen::VectorXd& y_stop);
  bool rhsJumps(double t, const Eigen::VectorXd& y);
  void restart(double t, const Eigen::VectorXd& y);
  void closeSegment();
  SolverFailure fail(double t, const std::string& flag, const std::string& detail) const;

  HybridOde& model_;
  const StepperFactory& make_;
  BreakpointPolicy bp_;
  const DriverOptions& drv_;
  Observer* obs_;
  std::vector<double> out_;
  size_t next_out_ = 0;
  std::vector<double> stops_;  // breakpoints (unless ignored), then t_final
  size_t next_stop_ = 0;
  std::unique_ptr<AdaptiveStepper> integ_;
  EventCore core_;
  bool segment_open_ = false, done_ = false;
  long last_nst_ = 0;
  StepCounters closed_;  // the counts of the closed segments (StepInfo's are cumulative)
  double t_cur_ = 0, t_last_sample_ = -std::numeric_limits<double>::infinity();
  Eigen::VectorXd y_cur_;
  Eigen::VectorXd y_step_, y_grid_;  // the state a step returned, a grid point's: sized once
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
  Eigen::VectorXd& y = y_grid_;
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
  Eigen::VectorXd& y = y_grid_;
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

// Per step: counters read into a struct, no map and no allocation (StepInfo is cumulative: the
// closed segments' counts plus this one's).
void Run::reportStep() {
  const long nst = integ_->numSteps();
  if (nst == last_nst_) return;
  last_nst_ = nst;
  if (!obs_) return;
  const StepCounters seg = integ_->stepCounters();
  StepCounters cum = closed_;
  cum += seg;
  StepInfo s;
  s.t = integ_->currentTime();
  s.h = seg.h;
  s.order = seg.order;
  s.mode = model_.mode();
  s.segment = static_cast<int>(res_.stats.segments.size());
  s.steps = cum.steps;
  s.rhs_evals = cum.rhs_evals;
  s.rhs_evals_ls = cum.rhs_evals_ls;
  s.jac_evals = cum.jac_evals;
  s.err_test_fails = cum.err_test_fails;
  s.nonlin_conv_fails = cum.nonlin_conv_fails;
  obs_->step(s);
}

void Run::record(const EventRecord& ev) {
  res_.events.push_back(ev);
  if (obs_) obs_->event(ev);
  core_.count(ev);
}

// Pre-event sample (old mode), the events, post-event sample (new mode), all at t.
void Run::publish(double t, const Eigen::VectorXd& y_pre, int mode_pre, const std::vector<EventRecord>& evs,
                  const Eigen::VectorXd& y_post) {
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
    Eigen::VectorXd y = y_root;
    const std::vector<EventRecord> evs = core_.crossing(t, y, i, found[i]);
    if (evs.empty()) continue;
    skipGridNear(t);
    publish(t, y_root, mode_before, evs, y);
    restart(t, y);
    return true;
  }
  return false;  // the crossing causes no event: the integrator just continues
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
  for (auto& e : core_.settle(t, y)) evs.push_back(e);
  if (evs.size() == 1) {
    emit(t, y_stop, mode_before, false);
    record(bp);
  } else {
    publish(t, y_stop, mode_before, evs, y);
  }
  if (bp_ == BreakpointPolicy::reinit || evs.size() > 1 || rhsJumps(t, y)) {
    restart(t, y);
  } else {
    integ_->setStopTime(stops_[next_stop_]);
  }
}

// Does the RHS jump at the breakpoint t (the left piece, which the segment sees at its end, against
// the right piece)? Under `stop` such a breakpoint still needs a new segment: CVODE's history
// carries the left slope, so every step from t has a local error of about h |f+ - f-|, and the
// error test cannot pass within its allowed failures (CV_ERR_FAILURE at the B.4 gain steps TGC8,
// TGC9). A continuous RHS (a kink, a table knot) agrees to rounding: 64 ulp per component.
bool Run::rhsJumps(double t, const Eigen::VectorXd& y) {
  const Eigen::Index n = y.size();
  Eigen::VectorXd left(n), right(n);
  model_.rhs(t, y.data(), left.data());
  model_.beginSegment(t);
  model_.rhs(t, y.data(), right.data());
  const double ulp64 = 64 * std::numeric_limits<double>::epsilon();
  for (Eigen::Index i = 0; i < n; ++i)
    if (std::fabs(right(i) - left(i)) > ulp64 * std::max(std::fabs(left(i)), std::fabs(right(i)))) return true;
  return false;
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
  closed_ += integ_->stepCounters();
  res_.stats.addSegment(integ_->segmentStats());
  segment_open_ = false;
}

HybridResult Run::go(const Eigen::VectorXd& y0) {
  const double t0 = drv_.t0;
  if (bp_ != BreakpointPolicy::ignore) {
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
    const auto evs = core_.settle(t0, y);
    model_.beginSegment(t0);
    integ_ = make_(t0, y);
    segment_open_ = true;
    integ_->setStopTime(stops_[0]);
    if (evs.empty()) {
      emit(t0, y, mode0, false);
    } else {
      publish(t0, y0, mode0, evs, y);
    }
    next_out_ = 1;
    y_cur_ = y;
    y_step_.resize(y.size());
    y_grid_.resize(y.size());
    Eigen::VectorXd& yr = y_step_;
    while (!done_) {
      double t = t_cur_;
      const StepReturn r = integ_->step(stops_[next_stop_], t, yr);
      t_cur_ = t;
      y_cur_ = yr;
      reportStep();
      integ_->checkWork();
      if (r == StepReturn::root && handleRoot(t, yr)) continue;
      if (r == StepReturn::tstop) {
        atStopTime(t, yr);
        continue;
      }
      emitGridThrough(t, yr);
      if (r == StepReturn::step && drv_.sample_steps && t > t_last_sample_) {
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

HybridResult runHybrid(HybridOde& model, const Eigen::VectorXd& y0, const StepperFactory& make,
                       BreakpointPolicy breakpoints, const DriverOptions& drv, Observer* observer) {
  validateDriver(drv);
  if (y0.size() != model.size()) {
    throw std::invalid_argument("initial state has " + std::to_string(y0.size()) + " entries, the model has " +
                                std::to_string(model.size()));
  }
  return Run(model, make, breakpoints, drv, observer).go(y0);
}

HybridResult runHybridCvode(HybridOde& model, const Eigen::VectorXd& y0, const CvodeOptions& opt,
                            const DriverOptions& drv, Observer* observer) {
  validateOptions(opt, model);
  const StepperFactory make = [&model, &opt](double t0, const Eigen::VectorXd& y) {
    return std::make_unique<CvodeStepper>(model, opt, t0, y);
  };
  return runHybrid(model, y0, make, opt.breakpoints, drv, observer);
}

}  // namespace lvsim
