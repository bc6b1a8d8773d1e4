#pragma once
// One field list per config struct (Drake's Serialize; the model's visitSection2): each visit*
// function template names every field of one case section with its key, unit and doc string, its
// kind (number, integer, flag, named choice, text) and its range, in the order of the case file.
// One list drives the case reader (io/run_case.cpp), the accepted keys (a key no list names is
// unknown), which integrator owns a [solver] key (for the case file and the command-line
// overrides), the /config attributes of every output file, and the key tables of
// docs/case-format.md. Rules that relate several fields (hmin <= hmax, klu needs an analytic
// Jacobian, ...) stay with the reader. The enum name tables are here once, for every reader.
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "lvsim/model/stop_rule.hpp"
#include "lvsim/sim/sim_case.hpp"

namespace lvsim {

// ---------------- named choices (one table for parsing and for printing) ----------------

template <class E>
using Names = std::vector<std::pair<const char*, E>>;

inline const Names<Variant>& variantNames() {
  static const Names<Variant> n{{"resolved", Variant::Resolved}, {"1967-literal", Variant::Literal1967}};
  return n;
}
inline const Names<Interp>& interpNames() {
  static const Names<Interp> n{{"linear", Interp::Linear}, {"cubic", Interp::Cubic}};
  return n;
}
inline const Names<SolverKind>& solverKindNames() {
  static const Names<SolverKind> n{{"cvode", SolverKind::Cvode}, {"arkode", SolverKind::Arkode}, {"rkg", SolverKind::Rkg}};
  return n;
}
inline const Names<CvodeMethod>& cvodeMethodNames() {
  static const Names<CvodeMethod> n{{"bdf", CvodeMethod::bdf}, {"adams", CvodeMethod::adams}};
  return n;
}
inline const Names<LinearSolverKind>& linearSolverNames() {
  static const Names<LinearSolverKind> n{{"dense", LinearSolverKind::dense}, {"klu", LinearSolverKind::klu}};
  return n;
}
inline const Names<JacobianKind>& jacobianNames() {
  static const Names<JacobianKind> n{{"analytic", JacobianKind::analytic}, {"dq", JacobianKind::dq}};
  return n;
}
inline const Names<BreakpointPolicy>& breakpointNames() {
  static const Names<BreakpointPolicy> n{
      {"ignore", BreakpointPolicy::ignore}, {"stop", BreakpointPolicy::stop}, {"reinit", BreakpointPolicy::reinit}};
  return n;
}
inline const Names<RkgForm>& rkgFormNames() {
  static const Names<RkgForm> n{{"gill", RkgForm::gill}, {"butcher", RkgForm::butcher}};
  return n;
}
inline const Names<RkgCoefficients>& rkgCoefficientNames() {
  static const Names<RkgCoefficients> n{{"exact", RkgCoefficients::Exact}, {"tables", RkgCoefficients::Tables}};
  return n;
}
inline const Names<ImpactLaw>& impactLawNames() {
  static const Names<ImpactLaw> n{{"seed", ImpactLaw::Seed}, {"momentum", ImpactLaw::Momentum}};
  return n;
}

template <class E>
std::string nameOf(const Names<E>& names, E e) {
  for (const auto& [n, v] : names)
    if (v == e) return n;
  return "?";
}

// ---------------- fields ----------------

enum class Range { any, positive, nonNegative };

// One key: its name in the section, unit ("1" for none; "rad", "rad/s" and "s" are read with
// units where the reader allows them), and what it means (the docs table's text).
struct Field {
  const char* key;
  const char* unit;
  const char* doc;
  bool required = false;
};

// A visitor V has number(Field, double&, Range), quantity(Field, double&) (a {value, units} pair
// or a bare SI number), integer(Field, int& | long&, long lowest), flag(Field, bool&),
// choice(Field, E&, const Names<E>&), text(Field, std::string&) and tolerance(Field, double&
// scalar, std::vector<double>& per state); a writer takes the same with const references.

// [solver] keys CVODE and ARKODE share.
template <class V, class Options>
void visitAdaptiveFields(V& v, Options& o) {
  v.number({"rtol", "1", "relative tolerance"}, o.rtol, Range::positive);
  v.tolerance({"atol", "SI", "absolute tolerance: one number, or an array with one entry per state"}, o.atol,
              o.atol_vec);
  v.number({"h0", "s", "first step (0: the integrator's estimate)"}, o.h0, Range::nonNegative);
  v.number({"hmin", "s", "smallest step (0: none); <= hmax"}, o.hmin, Range::nonNegative);
  v.number({"hmax", "s", "largest step (0: none)"}, o.hmax, Range::nonNegative);
  v.integer({"max_steps", "1", "internal steps allowed between two output times"}, o.max_steps, 1);
  v.choice({"breakpoints", "1", "at a coefficient or wind breakpoint: ignore, stop there, or stop and reinitialise"},
           o.breakpoints, breakpointNames());
}

// The [solver] keys of kind = "cvode".
template <class V, class Options>  // Options: CvodeOptions or const CvodeOptions (writers)
void visitCvodeFields(V& v, Options& o) {
  v.choice({"method", "1", "BDF (stiff) or Adams (non-stiff)"}, o.method, cvodeMethodNames());
  visitAdaptiveFields(v, o);
  v.integer({"max_order", "1", "largest order (0: 5 for BDF, 12 for Adams)"}, o.max_order, 0);
  v.flag({"stald", "1", "BDF stability-limit detection"}, o.stald);
  v.choice({"linear_solver", "1", "Newton linear solver (klu needs the analytic Jacobian)"}, o.linear_solver,
           linearSolverNames());
  v.choice({"jacobian", "1", "analytic or difference-quotient Jacobian"}, o.jacobian, jacobianNames());
}

// The [solver] keys of kind = "arkode".
template <class V, class Options>
void visitArkodeFields(V& v, Options& o) {
  v.text({"table", "1", "ARKODE Butcher table (ERK, DIRK or ImEx) by its ARKODE name"}, o.table);
  visitAdaptiveFields(v, o);
  v.number({"fixed_step", "s", "> 0: fixed steps, no error control (tables without an embedding need it)"},
           o.fixed_step, Range::nonNegative);
}

// The [solver] keys of kind = "rkg" (RkgOptions and the case's coefficient choice). The rule sets
// the case's one stop rule (setStopRule) after reading.
template <class V, class Case>  // Case: SimCase, const or not
void visitRkgFields(V& v, Case& c) {
  v.number({"dt", "s", "fixed step", true}, c.rkg.dt, Range::positive);
  v.choice({"rule", "1", "gimbal-stop rule at step boundaries"}, c.rkg.rule, stopRuleNames());
  v.choice({"form", "1", "Gill's register form or the plain Butcher tableau"}, c.rkg.form, rkgFormNames());
  v.choice({"coefficients", "1", "the cascade's K sets recomputed (exact) or interpolated (tables)"},
           c.rkg_coefficients, rkgCoefficientNames());
}

// The [solver] keys every integrator reads (besides kind).
template <class V, class Case>
void visitSolverCommonFields(V& v, Case& c) {
  v.number({"state_bound", "SI", "|state| beyond this ends the run failed"}, c.state_bound, Range::positive);
  v.flag({"coefficient_breaks", "1", "coefficient-table times are breakpoints"}, c.options.coefficient_breaks);
  v.flag({"wind_breaks", "1", "wind-profile crossings are breakpoints"}, c.options.wind_breaks);
}

// [stop] (its rule key restates solver.rule and is checked by the reader).
template <class V, class Stop>
void visitStopFields(V& v, Stop& s) {
  v.flag({"enabled", "1", "the gimbal stop acts"}, s.enabled);
  v.quantity({"beta_max", "rad", "stop angle, in (0, 90) deg"}, s.beta_max);
  v.choice({"impact", "1", "impact law at the stop"}, s.impact, impactLawNames());
  v.number({"release_eps", "rad/s^2", "release when s beta''_free < -release_eps"}, s.release_eps,
           Range::nonNegative);
}

// [aero] (its table key names a file and is read by the reader).
template <class V, class Aero>
void visitAeroFields(V& v, Aero& a) {
  v.flag({"nonlinear", "1", "E26 nonlinear rigid-body aero (needs the table)"}, a.nonlinear);
  v.quantity({"alpha_up", "rad", "switch to the table when |alpha| rises through this"}, a.alpha_up);
  v.quantity({"alpha_down", "rad", "switch back when |alpha| falls through this; 0 < alpha_down < alpha_up"},
             a.alpha_down);
  v.number({"v_floor", "m/s", "floor of V in alpha = phi - Y'/V + alpha_w"}, a.v_floor, Range::positive);
}

// The top-level choices (the vehicle file, t0 and t_final are read by the reader; it resolves the
// coefficient file's path).
template <class V, class Case>
void visitTopFields(V& v, Case& c) {
  v.choice({"variant", "1", "Section 2 variant (E3/E4)"}, c.variant, variantNames());
  v.choice({"interp", "1", "coefficient interpolation in time"}, c.interp, interpNames());
  v.text({"coefficient_file", "1", "coefficient file of lvsim data for the vehicle and variant (absent: computed)"},
         c.coefficient_file);
}

// [output]
template <class V, class Case>
void visitOutputFields(V& v, Case& c) {
  auto& d = c.driver;
  v.number({"dt_out", "s", "output grid t0 + k dt_out (0: t0 and t_final only)"}, d.dt_out, Range::nonNegative);
  v.flag({"sample_steps", "1", "also sample every internal step"}, d.sample_steps);
  v.integer({"chatter_max_events", "1", "chattering guard: events allowed within chatter_window"},
            d.chatter_max_events, 1);
  v.number({"chatter_window", "s", "chattering guard window"}, d.chatter_window, Range::positive);
  v.integer({"max_switches_per_instant", "1", "mode switches allowed at one time"}, d.max_switches_per_instant, 1);
  v.number({"eigen_dt", "s", "> 0: Jacobian eigenvalues every eigen_dt in /diagnostics"}, c.eigen_dt,
           Range::nonNegative);
}

// The keys a field list names (the owner of each [solver] key; the docs check).
struct KeyCollector {
  std::set<std::string> keys;
  template <class... Rest>
  void number(const Field& f, Rest&&...) { keys.insert(f.key); }
  template <class... Rest>
  void quantity(const Field& f, Rest&&...) { keys.insert(f.key); }
  template <class... Rest>
  void integer(const Field& f, Rest&&...) { keys.insert(f.key); }
  template <class... Rest>
  void flag(const Field& f, Rest&&...) { keys.insert(f.key); }
  template <class... Rest>
  void choice(const Field& f, Rest&&...) { keys.insert(f.key); }
  template <class... Rest>
  void text(const Field& f, Rest&&...) { keys.insert(f.key); }
  template <class... Rest>
  void tolerance(const Field& f, Rest&&...) { keys.insert(f.key); }
};

// The [solver] keys the integrator `kind` reads of its own.
template <class V, class Case>
void visitIntegratorFields(V& v, Case& c, SolverKind kind) {
  if (kind == SolverKind::Cvode) visitCvodeFields(v, c.cvode);
  if (kind == SolverKind::Arkode) visitArkodeFields(v, c.arkode);
  if (kind == SolverKind::Rkg) visitRkgFields(v, c);
}

}  // namespace lvsim
