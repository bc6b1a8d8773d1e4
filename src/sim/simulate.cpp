#include "sim/simulate.hpp"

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

RunOutcome simulate(Problem& p, const SimCase& c) {
  const std::unique_ptr<Integrator> integ = makeIntegrator(integratorName(c), settingsOf(c));
  return simulate(p, c, *integ);
}

RunOutcome simulate(Problem& p, const SimCase& c, Integrator& integrator) {
  RunRecorder rec = makeRecorder(*p.model, c.eigen_dt);
  RunOutcome out;
  out.solution = integrator.solve(*p.model, p.y0, driverOf(c, p), &rec);
  out.record = rec.record();
  out.status = statusOf(out.solution, integrator.name());
  out.status.variant = c.variant == Variant::Resolved ? "resolved" : "1967-literal";
  out.status.impact_law = c.stop.impact == ImpactLaw::Seed ? "seed" : "momentum";
  out.status.stop_rule = c.solver == SolverKind::Rkg ? toString(c.rkg.rule) : "event";
  return out;
}

}  // namespace lvsim
