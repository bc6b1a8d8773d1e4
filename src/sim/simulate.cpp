#include "lvsim/sim/simulate.hpp"

#include <algorithm>
#include <cmath>

namespace lvsim {

std::string integratorName(const SimCase& c) {
  switch (c.solver) {
    case SolverKind::Cvode: return c.cvode.method == CvodeMethod::bdf ? "cvode-bdf" : "cvode-adams";
    case SolverKind::Arkode: return "arkode:" + c.arkode.table;
    case SolverKind::Rkg: return "rkg";
  }
  return "?";
}

IntegratorSettings settingsOf(const SimCase& c) { return {c.cvode, c.arkode, c.rkg}; }

DriverOptions driverOf(const SimCase& c, const Problem& p) {
  DriverOptions d = c.driver;
  d.t0 = p.t0;
  d.t_final = p.t_final;
  return d;
}

namespace {

// Forwards to the recorder (and `also`), then checks the accepted state: the sample that diverged
// is recorded too.
struct DivergenceGuard : Observer {
  Observer& rec;
  Observer* also;
  std::vector<std::string> names;
  double bound;
  DivergenceGuard(Observer& r, Observer* a, std::vector<std::string> n, double b)
      : rec(r), also(a), names(std::move(n)), bound(b) {}
  void sample(double t, const Eigen::VectorXd& y, int mode, bool is_event_sample) override {
    rec.sample(t, y, mode, is_event_sample);
    if (also) also->sample(t, y, mode, is_event_sample);
    checkDivergence(t, y, names, bound);
  }
  void step(const StepInfo& i) override {
    rec.step(i);
    if (also) also->step(i);
  }
  void event(const EventRecord& e) override {
    rec.event(e);
    if (also) also->event(e);
  }
};

// The recorder's reservation: the output grid and a margin for event samples (they come in
// pairs). Capped: a finer grid, or sampled steps, grow the columns as they come.
std::size_t expectedSamples(const DriverOptions& d) {
  constexpr double kMax = 1 << 18;
  const double grid = d.dt_out > 0 ? std::floor((d.t_final - d.t0) / d.dt_out) + 2 : 2;
  const double n = grid + grid / 64 + 16;
  return static_cast<std::size_t>(std::isfinite(n) && n > 0 ? std::min(n, kMax) : kMax);
}

RunStatusInfo divergedStatus(const DivergenceError& e, const std::string& integrator) {
  RunStatusInfo st;
  st.ok = false;
  st.integrator = integrator;
  st.message = e.what();
  st.failure_flag = "diverged";
  st.failure_time = e.t();
  st.worst = e.worst();
  return st;
}

}  // namespace

RunOutcome simulate(Problem& p, const SimCase& c, Observer* also) {
  const std::unique_ptr<Integrator> integ = makeIntegrator(integratorName(c), settingsOf(c));
  return simulate(p, c, *integ, also);
}

RunOutcome simulate(Problem& p, const SimCase& c, Integrator& integrator, Observer* also) {
  RunRecorder rec = makeRecorder(*p.model, c.eigen_dt);
  const DriverOptions driver = driverOf(c, p);
  rec.reserve(expectedSamples(driver));
  DivergenceGuard guard(rec, also, p.model->stateNames(), c.state_bound);
  RunOutcome out;
  try {
    out.solution = integrator.solve(*p.model, p.y0, driver, &guard);
    out.status = statusOf(out.solution, integrator.name());
  } catch (const DivergenceError& e) {  // the statistics of the diverged segment are lost
    out.solution.status = RunStatus::failed;
    out.solution.message = e.what();
    out.solution.t_end = e.t();
    out.status = divergedStatus(e, integrator.name());
  }
  out.record = rec.takeRecord();
  out.status.variant = c.variant == Variant::Resolved ? "resolved" : "1967-literal";
  out.status.impact_law = c.stop.impact == ImpactLaw::Seed ? "seed" : "momentum";
  out.status.stop_rule = c.solver == SolverKind::Rkg ? toString(c.rkg.rule) : "event";
  return out;
}

}  // namespace lvsim
