// A user's own integrator plugged into lvsim: the classical fourth-order Runge-Kutta method with a
// fixed step, as an AdaptiveStepper under lvsim's hybrid driver (which does the output grid, the
// gimbal-stop events, mode switches, breakpoints and the chattering guard the same way for every
// integrator), registered in the integrator factory as "rk4" and run on a case:
//   rk4_integrator CASE.toml DT RUN.h5
// Witness crossings are located by bisection on the step's cubic Hermite interpolant, so the
// event times are accurate to the interpolant's O(h^4); every sample is within O(h^4) of the
// exact solution (docs/api.md compares it with CVODE).
#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "lvsim/io/output_provenance.hpp"
#include "lvsim/io/run_setup.hpp"
#include "lvsim/sim/simulate.hpp"

namespace {

using Eigen::VectorXd;

class Rk4Stepper : public lvsim::AdaptiveStepper {
 public:
  Rk4Stepper(lvsim::HybridOde& model, double h, double t0, const VectorXd& y0) : model_(model), h_(h) {
    reinit(t0, y0);
  }

  void reinit(double t, const VectorXd& y) override {
    t_ = t, y_ = y;
    f_ = rhs(t, y);
    g_ = witnesses(t, y);
    steps_ = rhs_evals_ = work_ = 0;
    roots_.assign(g_.size(), 0);
  }
  void setStopTime(double tstop) override { tstop_ = tstop; }

  lvsim::StepReturn step(double, double& t, VectorXd& y) override {
    const bool to_stop = t_ + h_ >= tstop_ - 1e-12 * std::abs(tstop_);  // never step over a stop time
    const double h = to_stop ? tstop_ - t_ : h_;
    last_ = {t_, y_, f_};
    const VectorXd k1 = f_, k2 = rhs(t_ + h / 2, y_ + h / 2 * k1), k3 = rhs(t_ + h / 2, y_ + h / 2 * k2),
                   k4 = rhs(t_ + h, y_ + h * k3);
    t_ = to_stop ? tstop_ : t_ + h;
    y_ += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    f_ = rhs(t_, y_);
    ++steps_, ++work_, h_last_ = h;
    if (!y_.allFinite()) throw failure("non_finite_state", "RK4 produced a non-finite state", t_);
    const lvsim::StepReturn r = locateRoot() ? lvsim::StepReturn::root
                                : to_stop    ? lvsim::StepReturn::tstop
                                             : lvsim::StepReturn::step;
    t = t_, y = y_;
    return r;
  }

  void checkWork() const override {
    if (work_ > kMaxStepsBetweenOutputs) throw failure("too_much_work", "more than 1e6 steps between outputs", t_);
  }
  void resetWorkCounter() override { work_ = 0; }
  // Cubic Hermite interpolant on the last step (from the end values and slopes: O(h^4)).
  void interpolate(double t, VectorXd& y) const override {
    const double h = t_ - last_.t, s = (t - last_.t) / h;
    const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s), h01 = s * s * (3 - 2 * s),
                 h11 = s * s * (s - 1);
    y = h00 * last_.y + h10 * h * last_.f + h01 * y_ + h11 * h * f_;
  }
  std::vector<int> rootsFound() const override { return roots_; }
  long numSteps() const override { return steps_; }
  double currentTime() const override { return t_; }
  double lastStep() const override { return h_last_; }
  lvsim::StatMap segmentStats() const override {
    return {{"steps", static_cast<double>(steps_)}, {"rhs_evals", static_cast<double>(rhs_evals_)},
            {"last_step", h_last_}, {"last_order", 4}};
  }
  lvsim::SolverFailure failure(const std::string& flag, const std::string& detail, double t) const override {
    return lvsim::SolverFailure(flag, t, {}, detail);
  }

 private:
  static constexpr long kMaxStepsBetweenOutputs = 1000000;
  struct Point {
    double t;
    VectorXd y, f;
  };

  VectorXd rhs(double t, const VectorXd& y) {
    VectorXd f(y.size());
    model_.rhs(t, y.data(), f.data());
    ++rhs_evals_;
    return f;
  }
  VectorXd witnesses(double t, const VectorXd& y) {
    VectorXd g(model_.numWitnesses());
    if (g.size() > 0) model_.witnesses(t, y.data(), g.data());
    return g;
  }
  // Did a witness cross in its direction within the last step? Then bisect the earliest crossing
  // on the interpolant to a time resolution of 1e-12 s and move the step's end to just past it
  // (where the witness has its new sign, as CVODE's root finder returns).
  bool locateRoot() {
    const VectorXd g1 = witnesses(t_, y_);
    double lo = last_.t, hi = t_;
    if (!crossed(g_, g1)) {
      g_ = g1;
      return false;
    }
    VectorXd y;
    while (hi - lo > 1e-12) {
      const double mid = 0.5 * (lo + hi);
      interpolate(mid, y);
      (crossed(g_, witnesses(mid, y)) ? hi : lo) = mid;
    }
    interpolate(hi, y);
    const VectorXd gh = witnesses(hi, y);
    roots_.assign(g_.size(), 0);
    for (Eigen::Index i = 0; i < g_.size(); ++i)
      if (crossedAt(i, g_(i), gh(i))) roots_[i] = gh(i) > g_(i) ? 1 : -1;
    t_ = hi, y_ = y, f_ = rhs(t_, y_), g_ = gh;
    return true;
  }
  bool crossedAt(Eigen::Index i, double a, double b) const {
    const int dir = model_.witnessDirection(static_cast<int>(i));
    const bool up = a < 0 && b >= 0, down = a > 0 && b <= 0;
    return dir > 0 ? up : dir < 0 ? down : up || down;
  }
  bool crossed(const VectorXd& a, const VectorXd& b) const {
    for (Eigen::Index i = 0; i < a.size(); ++i)
      if (crossedAt(i, a(i), b(i))) return true;
    return false;
  }

  lvsim::HybridOde& model_;
  double h_, t_ = 0, tstop_ = INFINITY, h_last_ = 0;
  VectorXd y_, f_, g_;
  Point last_;
  long steps_ = 0, rhs_evals_ = 0, work_ = 0;
  std::vector<int> roots_;
};

class Rk4Integrator : public lvsim::Integrator {
 public:
  explicit Rk4Integrator(double h) : h_(h) {}
  std::string name() const override { return "rk4"; }
  lvsim::Solution solve(lvsim::HybridOde& model, const VectorXd& y0, const lvsim::DriverOptions& drv,
                        lvsim::Observer* obs) override {
    const lvsim::StepperFactory make = [&](double t0, const VectorXd& y) {
      return std::make_unique<Rk4Stepper>(model, h_, t0, y);
    };
    return lvsim::runHybrid(model, y0, make, lvsim::BreakpointPolicy::reinit, drv, obs);
  }

 private:
  double h_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: rk4_integrator CASE.toml DT RUN.h5\n";
    return 2;
  }
  try {
    const double dt = std::stod(argv[2]);
    if (!(dt > 0 && std::isfinite(dt))) throw std::invalid_argument("DT must be finite and > 0");
    // Registered like a built-in: the factory now knows "rk4" (here with the step from the command line).
    lvsim::registerIntegrator("rk4", [dt](const std::string&, const lvsim::IntegratorSettings&) {
      return std::make_unique<Rk4Integrator>(dt);
    });
    lvsim::RunSetup s = lvsim::buildRun(lvsim::readRunCase(argv[1]));
    const std::unique_ptr<lvsim::Integrator> rk4 = lvsim::makeIntegrator("rk4", lvsim::settingsOf(s.run_case));
    const lvsim::RunOutcome run = lvsim::simulate(s, s.run_case, *rk4);
    lvsim::writeRunFile(argv[3], s, run, lvsim::makeProvenance(argc, argv, s.input_files));
    std::cout << run.status.integrator << ": " << (run.status.ok ? "ok" : run.status.message) << ", "
              << run.solution.stats.total.at("steps") << " steps, " << run.solution.events.size() << " events -> "
              << argv[3] << "\n";
    return run.status.ok ? 0 : 3;
  } catch (const std::exception& e) {
    std::cerr << "rk4_integrator: " << e.what() << "\n";
    return 2;
  }
}
