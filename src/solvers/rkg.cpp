#include "lvsim/solvers/rkg.hpp"

#include "lvsim/model/double_pair.hpp"
#include "lvsim/model/format.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace lvsim {

namespace {

// Gill (1951) in Romanelli's notation (Ralston & Wilf 1960), with s = sqrt(1/2):
//   k_j = h f(t_j, y_{j-1});  r_j = a_j (k_j - b_j q_{j-1});  y_j = y_{j-1} + r_j;
//   q_j = q_{j-1} + 3 [y_j - y_{j-1}] - c_j k_j,
// a = (1/2, 1 - s, 1 + s, 1/6), b = (2, 1, 1, 2), c = (1/2, 1 - s, 1 + s, 1/2),
// t_j = t, t + h/2, t + h/2, t + h. In exact arithmetic q_4 = 0 whatever q_0; in floating point
// q_4 = 3 x (the rounding of the four y additions), and q_0 enters y_4 as -q_0/3, so carrying q to
// the next step removes it. [.] is the increment actually stored (Gill's point): the IBM SSP
// RKGS uses r_j there instead, which compensates nothing in binary arithmetic.
const double kS = std::sqrt(0.5);
const double kGillA[4] = {0.5, 1.0 - kS, 1.0 + kS, 1.0 / 6.0};
const double kGillB[4] = {2.0, 1.0, 1.0, 2.0};
const double kGillC[4] = {0.5, 1.0 - kS, 1.0 + kS, 0.5};

// The same method as a Butcher tableau (Hipparchus GillIntegrator).
const double kA21 = 0.5;
const double kA31 = (std::sqrt(2.0) - 1.0) / 2.0, kA32 = (2.0 - std::sqrt(2.0)) / 2.0;
const double kA42 = -std::sqrt(2.0) / 2.0, kA43 = (2.0 + std::sqrt(2.0)) / 2.0;
const double kB1 = 1.0 / 6.0, kB2 = (2.0 - std::sqrt(2.0)) / 6.0;
const double kB3 = (2.0 + std::sqrt(2.0)) / 6.0, kB4 = 1.0 / 6.0;

std::string num(double v) { return formatNumber(v, 17); }

}  // namespace

std::string toString(RkgForm form) { return form == RkgForm::gill ? "gill" : "butcher"; }

RkgStepper::RkgStepper(int n, RkgForm form) : form_(form) {
  if (n <= 0) throw std::invalid_argument("RKG: state size must be positive, got " + std::to_string(n));
  q_ = Eigen::VectorXd::Zero(n);
  k_.resize(n);
  if (form_ == RkgForm::butcher) {
    k1_.resize(n);
    k2_.resize(n);
    k3_.resize(n);
    yt_.resize(n);
  }
}

void RkgStepper::setRegisterQ(const Eigen::VectorXd& q) {
  if (q.size() != q_.size()) throw std::invalid_argument("RKG: register size mismatch");
  q_ = q;
}

void RkgStepper::step(const RkgRhs& f, double t, double h, Eigen::VectorXd& y,
                      bool end_on_breakpoint) {
  if (y.size() != q_.size()) throw std::invalid_argument("RKG: state size mismatch");
  const double t_last =
      end_on_breakpoint ? std::nextafter(t + h, -std::numeric_limits<double>::infinity()) : t + h;
  if (form_ == RkgForm::gill) {
    stepGill(f, t, h, y, t_last);
  } else {
    stepButcher(f, t, h, y, t_last);
  }
  rhs_evals_ += 4;
}

namespace {

// Gill's update of one element, or of two at once (DoublePair: the same values).
template <class V>
void gillUpdate(V k_f, V& y, V& q, double h, double a, double b, double c) {
  const V k = h * k_f;
  const V y_old = y;
  y = y_old + a * (k - b * q);
  const V r_stored = y - y_old;  // exact when |increment| <= |y| (Sterbenz)
  q += 3.0 * r_stored - c * k;
}

// One Gill stage on the raw arrays (k_f = the stage's f), two elements at a time: the plain loop
// stayed scalar at -O2 (20 instructions per element, 13 % of an RKG exact run).
void gillStage(int j, double h, Eigen::Index n, const double* k_f, double* y, double* q) {
  const double a = kGillA[j], b = kGillB[j], c = kGillC[j];
  Eigen::Index i = 0;
  for (; i + 1 < n; i += 2) {
    DoublePair yv = loadPair(y + i), qv = loadPair(q + i);
    gillUpdate(loadPair(k_f + i), yv, qv, h, a, b, c);
    storePair(y + i, yv);
    storePair(q + i, qv);
  }
  if (i < n) gillUpdate(k_f[i], y[i], q[i], h, a, b, c);
}

}  // namespace

void RkgStepper::stepGill(const RkgRhs& f, double t, double h, Eigen::VectorXd& y, double t_last) {
  const double tj[4] = {t, t + 0.5 * h, t + 0.5 * h, t_last};
  for (int j = 0; j < 4; ++j) {
    f(tj[j], y.data(), k_.data());
    gillStage(j, h, y.size(), k_.data(), y.data(), q_.data());
  }
}

void RkgStepper::stepButcher(const RkgRhs& f, double t, double h, Eigen::VectorXd& y,
                             double t_last) {
  f(t, y.data(), k1_.data());
  yt_ = y + h * kA21 * k1_;
  f(t + 0.5 * h, yt_.data(), k2_.data());
  yt_ = y + h * (kA31 * k1_ + kA32 * k2_);
  f(t + 0.5 * h, yt_.data(), k3_.data());
  yt_ = y + h * (kA42 * k2_ + kA43 * k3_);
  f(t_last, yt_.data(), k_.data());
  y += h * (kB1 * k1_ + kB2 * k2_ + kB3 * k3_ + kB4 * k_);
}

namespace {

bool crossed(double g0, double g1, int direction) {
  const bool rising = g0 < 0 && g1 >= 0, falling = g0 > 0 && g1 <= 0;
  return direction > 0 ? rising : direction < 0 ? falling : (rising || falling);
}

// One run of the driver: the step loop and the located/held crossings; the events themselves go
// through the shared event core (hybrid_events.hpp).
class RkgRun {
 public:
  RkgRun(HybridOde& model, const RkgOptions& opt, const RkgSampleFn& on_sample, const RkgEventFn& on_event)
      : model_(model), opt_(opt), on_sample_(on_sample), on_event_(on_event), stepper_(model.size(), opt.form),
        f_([this](double t, const double* y, double* yd) { rhs(t, y, yd); }),
        core_(model, opt.guard, [](double t, const std::string& flag, const std::string& detail) {
          return SolverFailure(flag, t, {}, detail);
        }) {}

  StatMap run(double t0, Eigen::VectorXd& y);
  double timeReached() const { return t_; }
  // The statistics so far (also after a failure).
  StatMap finish();

 private:
  struct Candidate {
    int witness;
    int direction;
    double tau;  // time into the step
  };

  double gridTime(long n) const { return t0_ + static_cast<double>(n) * opt_.dt; }
  void checkOptions(double t0, const Eigen::VectorXd& y) const;
  void rhs(double t, const double* y, double* ydot);
  void sample(double t, const Eigen::VectorXd& y, int mode, bool is_event) {
    // An event's after-sample already carries the state at its time: no second grid sample there
    // (readers split the trajectory at before/after pairs and expect no other repeated time).
    if (!is_event && t == last_event_sample_t_) return;
    if (is_event) last_event_sample_t_ = t;
    if (on_sample_) on_sample_(t, y, mode, is_event);
  }
  // g(t, y) into `g` (sized once per mode: no allocation per step).
  void witnessValues(double t, const Eigen::VectorXd& y, Eigen::VectorXd& g);
  void findCrossings(const Eigen::VectorXd& g0, const Eigen::VectorXd& g1, double h);
  double locate(const Candidate& c, double t, double h, const Eigen::VectorXd& y0,
                const Eigen::VectorXd& q0, double g0, Eigen::VectorXd& y, Eigen::VectorXd& q);
  double stepWithEvents(double t, double target, bool on_breakpoint, Eigen::VectorXd& y);
  bool handle(double t, Eigen::VectorXd& y, int witness, int direction);
  void publish(const std::vector<EventRecord>& evs);
  void checkFinite(double t, const Eigen::VectorXd& y) const;

  HybridOde& model_;
  const RkgOptions& opt_;
  const RkgSampleFn& on_sample_;
  const RkgEventFn& on_event_;
  RkgStepper stepper_;
  RkgRhs f_;
  EventCore core_;
  double t0_ = 0, t_ = 0, min_step_ = 0;
  double last_event_sample_t_ = std::numeric_limits<double>::quiet_NaN();
  SegmentClock clock_;
  // The statistics as plain counters (a map lookup per step was most of the loop's own cost).
  struct Counts {
    long steps = 0, events = 0, breakpoints = 0, locate_steps = 0, witness_evals = 0, post_step_changes = 0;
  } counts_;
  std::vector<double> breakpoints_;  // the model's, over the whole run (fixed times), sorted
  std::size_t next_bp_ = 0;
  // Work vectors of a step, sized at the start: the step loop allocates nothing.
  Eigen::VectorXd g0_, g1_, g_loc_, y0_, q0_, y_before_;
  std::vector<Candidate> cands_;
  // g1_ holds the witnesses at the state the next step starts from (no event, no new segment since).
  bool g_carried_ = false;
};

void RkgRun::checkOptions(double t0, const Eigen::VectorXd& y) const {
  if (!(std::isfinite(opt_.dt) && opt_.dt > 0))
    throw std::invalid_argument("RKG: dt must be finite and > 0, got " + num(opt_.dt));
  if (!(std::isfinite(opt_.t_end) && std::isfinite(t0) && opt_.t_end > t0))
    throw std::invalid_argument("RKG: t_end (" + num(opt_.t_end) + ") must be finite and > t0 (" +
                                num(t0) + ")");
  if (y.size() != model_.size())
    throw std::invalid_argument("RKG: state has " + std::to_string(y.size()) +
                                " entries, model has " + std::to_string(model_.size()));
  if (!y.allFinite()) throw std::invalid_argument("RKG: initial state is not finite");
  if (opt_.output_every < 1)
    throw std::invalid_argument("RKG: output_every must be >= 1, got " +
                                std::to_string(opt_.output_every));
  if (opt_.output_dt < 0 || !std::isfinite(opt_.output_dt))
    throw std::invalid_argument("RKG: output_dt must be finite and >= 0, got " + num(opt_.output_dt));
  if (opt_.output_dt > 0) {
    const double m = std::round(opt_.output_dt / opt_.dt);
    if (m < 1 || std::abs(m * opt_.dt - opt_.output_dt) > 1e-9 * opt_.output_dt)
      throw std::invalid_argument("RKG: output_dt (" + num(opt_.output_dt) +
                                  ") is not a multiple of dt (" + num(opt_.dt) + ")");
  }
  if (opt_.locate_max_iter < 1 || !(opt_.locate_rtol > 0 && opt_.locate_rtol < 1))
    throw std::invalid_argument("RKG: locate_max_iter must be >= 1, locate_rtol in (0, 1)");
  validateGuard(opt_.guard);
}

// A model exception is a failure of the run at t (CVODE's rhs trampoline does the same).
void RkgRun::rhs(double t, const double* y, double* ydot) {
  try {
    model_.rhs(t, y, ydot);
  } catch (const SolverFailure&) {
    throw;
  } catch (const std::exception& e) {
    throw SolverFailure("rhs_failure", t, {}, std::string("rhs threw: ") + e.what());
  }
}

// A non-finite state is a failure at t naming the non-finite components.
void RkgRun::checkFinite(double t, const Eigen::VectorXd& y) const {
  // x * 0 is 0 for a finite x and NaN otherwise: one vectorised sum (allFinite's loop is not).
  if ((y.array() * 0.0).sum() == 0.0) return;
  const auto names = model_.stateNames();
  std::vector<WeightedError> bad;
  for (Eigen::Index i = 0; i < y.size(); ++i)
    if (!std::isfinite(y(i)))
      bad.push_back({i < static_cast<Eigen::Index>(names.size()) ? names[i] : "y[" + std::to_string(i) + "]", y(i)});
  throw SolverFailure("non_finite_state", t, bad, "RKG: state " + bad.front().name + " is not finite");
}

void RkgRun::witnessValues(double t, const Eigen::VectorXd& y, Eigen::VectorXd& g) {
  g.resize(model_.numWitnesses());  // a no-op unless the mode changed the count
  if (g.size() > 0) {
    model_.witnesses(t, y.data(), g.data());
    ++counts_.witness_evals;
  }
}

// Crossed witnesses into cands_, earliest first by linear interpolation of g over the step.
void RkgRun::findCrossings(const Eigen::VectorXd& g0, const Eigen::VectorXd& g1, double h) {
  cands_.clear();
  for (Eigen::Index i = 0; i < g0.size(); ++i) {
    const int dir = model_.witnessDirection(static_cast<int>(i));
    if (!crossed(g0(i), g1(i), dir)) continue;
    cands_.push_back({static_cast<int>(i), g1(i) > g0(i) ? 1 : -1, h * g0(i) / (g0(i) - g1(i))});
  }
  std::sort(cands_.begin(), cands_.end(), [](const Candidate& a, const Candidate& b) { return a.tau < b.tau; });
}

// Illinois iteration on phi(tau) = g_i(t + tau, y(tau)), y(tau) one RKG step of length tau from
// the step start. Returns tau on the post-crossing side of the root; y, q hold its state.
double RkgRun::locate(const Candidate& c, double t, double h, const Eigen::VectorXd& y0,
                      const Eigen::VectorXd& q0, double g0, Eigen::VectorXd& y,
                      Eigen::VectorXd& q) {
  const double sigma = g0 > 0 ? 1.0 : -1.0;  // pre-crossing sign
  witnessValues(t + h, y, g_loc_);
  double a = 0, fa = g0, b = h, fb = g_loc_(c.witness);
  const double tol = std::max(opt_.locate_rtol * h, 4 * std::numeric_limits<double>::epsilon() *
                                                        std::abs(t + h));
  int side = 0;
  Eigen::VectorXd yc;
  for (int it = 0; it < opt_.locate_max_iter && b - a > tol && fb != 0; ++it) {
    double tau = b - fb * (b - a) / (fb - fa);
    if (!(tau > a && tau < b)) tau = 0.5 * (a + b);
    yc = y0;
    stepper_.setRegisterQ(q0);
    stepper_.step(f_, t, tau, yc);
    ++counts_.locate_steps;
    witnessValues(t + tau, yc, g_loc_);
    const double gc = g_loc_(c.witness);
    if (gc * sigma <= 0) {  // post side: the new upper end
      b = tau;
      fb = gc;
      y = yc;
      q = stepper_.registerQ();
      if (side == 1) fa *= 0.5;
      side = 1;
    } else {
      a = tau;
      fa = gc;
      if (side == -1) fb *= 0.5;
      side = -1;
    }
  }
  stepper_.setRegisterQ(q);
  return b;
}

// After-sample and record of each event of one instant (the register's rounding estimate
// belongs to the old y, so it restarts).
void RkgRun::publish(const std::vector<EventRecord>& evs) {
  for (const EventRecord& ev : evs) {
    ++counts_.events;
    stepper_.resetRegister();
    sample(ev.t, ev.y_after, ev.mode_after, true);
    if (on_event_) on_event_(ev);
    core_.count(ev);
  }
}

// The crossing through the event core. Returns whether an event happened.
bool RkgRun::handle(double t, Eigen::VectorXd& y, int witness, int direction) {
  const int mode0 = model_.mode();
  y_before_ = y;
  const std::vector<EventRecord> evs = core_.crossing(t, y, witness, direction);
  if (evs.empty()) return false;
  sample(t, y_before_, mode0, true);
  publish(evs);
  return true;
}

// One step from t towards target, possibly shortened onto a located event. Returns the time
// reached; y holds the state there, events handled.
double RkgRun::stepWithEvents(double t, double target, bool on_breakpoint, Eigen::VectorXd& y) {
  if (g_carried_) std::swap(g0_, g1_);  // g at (t, y) is the last step's g1: the same values
  else witnessValues(t, y, g0_);
  g_carried_ = false;
  if (opt_.rule == StopRule::located) {  // the step start, for the located crossing
    y0_ = y;
    q0_ = stepper_.registerQ();
  }
  const Eigen::VectorXd &g0 = g0_, &y0 = y0_, &q0 = q0_;
  const double h = target - t;
  stepper_.step(f_, t, h, y, on_breakpoint);
  ++counts_.steps;
  double t_new = target;
  if (opt_.rule == StopRule::clamp1967 && model_.postStep(t_new, y)) {
    ++counts_.post_step_changes;
    stepper_.resetRegister();
  }
  checkFinite(t_new, y);
  witnessValues(t_new, y, g1_);
  findCrossings(g0, g1_, h);
  const std::vector<Candidate>& cands = cands_;
  if (cands.empty()) {
    g_carried_ = true;  // nothing changed y or the mode after g1: the next step starts with it
    return t_new;
  }
  if (opt_.rule == StopRule::located) {
    Eigen::VectorXd y_best = y, q_best = stepper_.registerQ(), y_c, q_c;
    const Eigen::VectorXd y_full = y, q_full = q_best;
    const Candidate* best = nullptr;
    double tau_best = h;
    for (const Candidate& c : cands) {
      y_c = y_full;
      q_c = q_full;
      const double tau = locate(c, t, h, y0, q0, g0(c.witness), y_c, q_c);
      if (!best || tau < tau_best) {
        best = &c;
        tau_best = tau;
        y_best = y_c;
        q_best = q_c;
      }
    }
    y = y_best;
    stepper_.setRegisterQ(q_best);
    t_new = (t + tau_best >= target - min_step_) ? target : t + tau_best;
    handle(t_new, y, best->witness, best->direction);
    return t_new;
  }
  for (const Candidate& c : cands)
    if (handle(t_new, y, c.witness, c.direction)) break;
  return t_new;
}

StatMap RkgRun::run(double t0, Eigen::VectorXd& y) {
  checkOptions(t0, y);
  clock_.restart();
  t0_ = t_ = t0;
  min_step_ = 1e-10 * opt_.dt;
  const long every = opt_.output_dt > 0 ? std::lround(opt_.output_dt / opt_.dt) : opt_.output_every;
  breakpoints_ = model_.breakpoints(t0, opt_.t_end);
  const Eigen::Index n_y = y.size();
  for (Eigen::VectorXd* v : {&y0_, &q0_, &y_before_}) v->resize(n_y);
  cands_.reserve(8);
  double t = t0;
  model_.beginSegment(t);
  sample(t, y, model_.mode(), false);
  publish(core_.settle(t, y));  // the initial mode may already be left at t0
  long n = 0;  // index of the last grid point reached
  while (t < opt_.t_end) {
    double t_grid = std::min(gridTime(n + 1), opt_.t_end);
    if (opt_.t_end - t_grid < min_step_) t_grid = opt_.t_end;
    double target = t_grid;
    bool on_bp = false;
    // The first breakpoint in (t + min_step, t_grid] (the list is sorted and t only grows).
    while (next_bp_ < breakpoints_.size() && breakpoints_[next_bp_] <= t + min_step_) ++next_bp_;
    if (next_bp_ < breakpoints_.size() && breakpoints_[next_bp_] <= t_grid) {
      const double bp = breakpoints_[next_bp_];
      on_bp = true;
      if (bp < t_grid - min_step_) target = bp;
      else target = t_grid = bp;  // a breakpoint within rounding of the grid replaces it
    }
    t = t_ = stepWithEvents(t, target, on_bp, y);
    if (on_bp && t == target) {
      ++counts_.breakpoints;
      model_.beginSegment(t);  // the next step starts on the new side of the discontinuity
      g_carried_ = false;      // and a witness may read the segment (a gain switch)
    }
    if (t == t_grid) {
      ++n;
      if (n % every == 0 || t >= opt_.t_end) sample(t, y, model_.mode(), false);
    }
  }
  return finish();
}

StatMap RkgRun::finish() {
  StatMap s;
  s["steps"] = static_cast<double>(counts_.steps);
  s["rhs_evals"] = static_cast<double>(stepper_.rhsEvals());
  s["events"] = static_cast<double>(counts_.events);
  s["breakpoints"] = static_cast<double>(counts_.breakpoints);
  s["locate_steps"] = static_cast<double>(counts_.locate_steps);
  s["witness_evals"] = static_cast<double>(counts_.witness_evals);
  s["post_step_changes"] = static_cast<double>(counts_.post_step_changes);
  s["dt"] = opt_.dt;
  s["t_start"] = t0_;
  s["t_end"] = t_;
  s["wall_time_s"] = clock_.wallSeconds();
  s["cpu_time_s"] = clock_.cpuSeconds();
  return s;
}

}  // namespace

StatMap runRkg(HybridOde& model, double t0, Eigen::VectorXd& y, const RkgOptions& opt,
               const RkgSampleFn& on_sample, const RkgEventFn& on_event) {
  RkgRun run(model, opt, on_sample, on_event);
  return run.run(t0, y);
}

HybridResult runHybridRkg(HybridOde& model, double t0, const Eigen::VectorXd& y0, const RkgOptions& opt,
                          Observer* observer) {
  HybridResult res;
  const RkgSampleFn on_sample = [&](double t, const Eigen::VectorXd& y, int mode, bool is_event) {
    if (observer) observer->sample(t, y, mode, is_event);
  };
  const RkgEventFn on_event = [&](const EventRecord& ev) {
    res.events.push_back(ev);
    if (observer) observer->event(ev);
  };
  RkgRun run(model, opt, on_sample, on_event);
  Eigen::VectorXd y = y0;
  try {
    res.stats.addSegment(run.run(t0, y));
  } catch (const SolverFailure& f) {
    res.stats.addSegment(run.finish());
    res.status = RunStatus::failed;
    res.message = f.what();
    res.failure = f;
  }
  res.t_end = run.timeReached();
  res.y_end = y;  // on failure: the state where it failed
  res.mode_end = model.mode();
  return res;
}

}  // namespace lvsim
