#pragma once
// One field list per config struct (Drake's Serialize; the model's visitSection2): each visit*
// function template names every field of one case section with its key, unit and one-line meaning,
// its kind (number, integer, flag, named choice, text, path, array) and its range, in the order of
// the case file. One list drives the case reader (io/run_case.cpp), the accepted keys (a key no
// list names is unknown), which integrator owns a [solver] key (for the case file and the
// command-line overrides), the /config attributes of every output file, and the key tables of
// docs/case-format.md (generated from the lists: `lvsim case-keys`, scripts/update_case_docs.py).
// The lists of the sections that name files (the top level, [aero], [wind]) are in io
// (io/case_schema.hpp, io/wind_io.hpp). Rules that relate several fields (hmin <= hmax, klu needs
// an analytic Jacobian, the filter constants an option needs, ...) stay with the reader. The enum
// name tables are here once, for every reader.
#include <limits>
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
inline const Names<NonlinearSolverKind>& nonlinearSolverNames() {
  static const Names<NonlinearSolverKind> n{{"newton", NonlinearSolverKind::newton},
                                            {"fixed_point", NonlinearSolverKind::fixed_point}};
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
inline const Names<NotchOption>& notchNames() {
  static const Names<NotchOption> n{{"A", NotchOption::A}, {"B", NotchOption::B}, {"C", NotchOption::C}};
  return n;
}
// [stop] rule restates the one stop rule (solver.rule) from the model's side: clamp or events.
inline const Names<bool>& stopEquationNames() {
  static const Names<bool> n{{"event", false}, {"1967-clamp", true}};
  return n;
}
enum class GainForm { steps, b4 };
inline const Names<GainForm>& gainFormNames() {
  static const Names<GainForm> n{{"steps", GainForm::steps}, {"B.4", GainForm::b4}};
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

enum class Range { any, positive, nonNegative, sign };  // sign: 1 or -1

// One key: its name in the section, unit ("1" for none; "rad" and "rad/s" are read as {value,
// units} quantities), what it means (the docs table's text), whether it is required, and the
// default's text where the struct's value does not say it (nullptr: the value is the default).
struct Field {
  const char* key;
  const char* unit;
  const char* doc;
  bool required = false;
  const char* default_text = nullptr;
};

// A visitor V has number(Field, double&, Range), scaled(Field, double& si, double unit_si, Range)
// (a bare number in the key's unit, e.g. km, held in SI), quantity(Field, double&) (a {value, units} pair),
// integer(Field, I&, long lowest, long highest) (I an integer or an enum of integer values),
// flag(Field, bool&), choice(Field, E&, const Names<E>&, const char* noun) (noun: the message's
// "unknown NOUN 'x'"), text(Field, std::string&), path(Field, std::string&) (a file name,
// resolved against the case file's directory), numbers(Field, std::vector<double>&) and
// scalarOrArray(Field, double& scalar, std::vector<double>& array, Range); a writer takes the same
// with const references.

constexpr long kIntMax = std::numeric_limits<int>::max();

// solver.kind (read first: it decides which integrator's list reads the other keys).
template <class V, class Case>
void visitSolverKindField(V& v, Case& c) {
  v.choice({"kind", "1", "the integrator"}, c.solver, solverKindNames());
}

// [solver] keys CVODE and ARKODE share.
template <class V, class Options>
void visitAdaptiveFields(V& v, Options& o) {
  v.number({"rtol", "1", "relative tolerance"}, o.rtol, Range::positive);
  v.scalarOrArray({"atol", "SI", "absolute tolerance: one number, or an array with one entry per state"}, o.atol,
                  o.atol_vec, Range::positive);
  v.number({"h0", "s", "first step (0: the integrator's estimate)"}, o.h0, Range::nonNegative);
  v.number({"hmin", "s", "smallest step (0: none); <= hmax"}, o.hmin, Range::nonNegative);
  v.number({"hmax", "s", "largest step (0: none)"}, o.hmax, Range::nonNegative);
  v.integer({"max_steps", "1", "internal steps allowed between two output times"}, o.max_steps, 1, kIntMax);
  v.choice({"breakpoints", "1", "at a coefficient or wind breakpoint: ignore, stop there, or stop and reinitialise"},
           o.breakpoints, breakpointNames());
}

// The [solver] keys of kind = "cvode".
template <class V, class Options>  // Options: CvodeOptions or const CvodeOptions (writers)
void visitCvodeFields(V& v, Options& o) {
  v.choice({"method", "1", "BDF (stiff) or Adams (non-stiff)"}, o.method, cvodeMethodNames());
  visitAdaptiveFields(v, o);
  v.integer({"max_order", "1", "largest order (0: 5 for BDF, 12 for Adams)"}, o.max_order, 0, kIntMax);
  v.flag({"stald", "1", "BDF stability-limit detection"}, o.stald);
  v.choice({"nonlinear_solver", "1",
            "newton (with linear_solver and jacobian) or fixed_point iteration (neither; non-stiff steps, Adams)"},
           o.nonlinear_solver, nonlinearSolverNames());
  v.integer({"fixed_point_m", "1", "fixed_point: Anderson acceleration depth (0: plain iteration)"}, o.fixed_point_m, 0,
            kIntMax);
  // Newton's keys only with Newton, so that /config of a fixed-point run names no linear solver
  // or Jacobian (readers: nonlinear_solver is read just above; checkCvode refuses them by name).
  if (o.nonlinear_solver != NonlinearSolverKind::newton) return;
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
  v.flag({"mass_matrix", "1",
          "hand ARKODE the vehicle's M(t) y' = F (false: y' = the CVODE right-hand side, M solved inside it)"},
         o.mass_matrix);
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

// [stop] rule: the model's side of the one stop rule (true: the 1967 clamp), restating solver.rule;
// the reader checks the two agree.
template <class V, class Clamp>
void visitStopRuleField(V& v, Clamp& clamp) {
  v.choice({"rule", "1", "stop equations; 1967-clamp only with solver.kind = \"rkg\" and solver.rule = \"1967-clamp\"",
            false, "event (1967-clamp if solver.rule is)"},
           clamp, stopEquationNames());
}

// [aero] (its table key names a file: io/case_schema.hpp adds it).
template <class V, class Aero>
void visitAeroFields(V& v, Aero& a) {
  v.flag({"nonlinear", "1", "E26 nonlinear rigid-body aero (needs the table)"}, a.nonlinear);
  v.quantity({"alpha_up", "rad", "switch to the table when |alpha| rises through this"}, a.alpha_up);
  v.quantity({"alpha_down", "rad", "switch back when |alpha| falls through this; 0 < alpha_down < alpha_up"},
             a.alpha_down);
  v.number({"v_floor", "m/s", "floor of V in alpha = phi - Y'/V + alpha_w"}, a.v_floor, Range::positive);
}

// The top-level keys of the simulation settings (the vehicle file: io/case_schema.hpp). The
// reader checks t_final > t0 and, with the vehicle, that [t0, t_final] lies within its nodes.
template <class V, class Case>
void visitTopFields(V& v, Case& c) {
  v.choice({"variant", "1", "Section 2 variant (E3/E4)"}, c.variant, variantNames());
  v.choice({"interp", "1", "coefficient interpolation in time"}, c.interp, interpNames());
  v.number({"t0", "s", "start time (flight time)"}, c.t0, Range::nonNegative);
  v.number({"t_final", "s", "end time, > t0; [t0, t_final] within the vehicle's time nodes"}, c.t_final, Range::any);
  v.path({"coefficient_file", "1", "coefficient file of lvsim data for the vehicle and variant (absent: computed)"},
         c.coefficient_file);
}

// ---------------- [control] ----------------

template <class V, class Control>
void visitControlFields(V& v, Control& c) {
  v.integer({"option", "1", "control Option 1 (F_N, F_rg, F_a) or Option 2 (F_pg, F_rg, F_a)", true}, c.option, 1, 2);
  v.choice({"notch", "1", "F_N form (Option 1 only)"}, c.notch, notchNames());
  v.flag({"use_integral", "1", "the a2/s integrator as the state z_I (E9)"}, c.use_integral);
  v.flag({"option2_printed_form", "1", "E8 printed g3 Y' + g4 Y'' (Option 2 only; needs actuator = true)"},
         c.option2_printed_form);
  v.flag({"actuator", "1", "A(s) in the loop (false: beta_A = beta_c)"}, c.actuator);
}

// [control.filters]: q_k = 1 + (2 zeta_k/omega_k) s + s^2/omega_k^2, l_k = 1 + s/omega_k (B.37-B.46).
// The constants the option's filters use are required (the reader names a missing one).
template <class V, class Filters>
void visitFilterFields(V& v, Filters& f) {
  v.number({"zeta1", "1", "zeta of q1 (F_N; F_pg)", false, "none"}, f.zeta1, Range::any);
  v.number({"zeta2", "1", "zeta of q2 (F_N)", false, "none"}, f.zeta2, Range::any);
  v.number({"zeta3", "1", "zeta of q3 (F_N; F_pg)", false, "none"}, f.zeta3, Range::any);
  v.number({"zeta4", "1", "zeta of q4 (F_N B, C; F_pg)", false, "none"}, f.zeta4, Range::any);
  v.number({"zeta5", "1", "zeta of q5 (F_N C; Option 2 F_rg)", false, "none"}, f.zeta5, Range::any);
  v.number({"zeta6", "1", "zeta of q6 (Option 2 F_rg)", false, "none"}, f.zeta6, Range::any);
  v.number({"zeta7", "1", "zeta of q7 (Option 2 F_rg)", false, "none"}, f.zeta7, Range::any);
  v.number({"zeta8", "1", "zeta of q8 (Option 2 F_rg)", false, "none"}, f.zeta8, Range::any);
  v.quantity({"omega1", "rad/s", "omega of q1 (F_N; F_pg)", false, "none"}, f.omega1);
  v.quantity({"omega2", "rad/s", "omega of q2 (F_N); of l2 (F_pg)", false, "none"}, f.omega2);
  v.quantity({"omega3", "rad/s", "omega of q3 (F_N; F_pg)", false, "none"}, f.omega3);
  v.quantity({"omega4", "rad/s", "omega of q4 (F_N B, C; F_pg)", false, "none"}, f.omega4);
  v.quantity({"omega5", "rad/s", "omega of l5 (F_N B), of q5 (F_N C; Option 2 F_rg)", false, "none"}, f.omega5);
  v.quantity({"omega6", "rad/s", "omega of q6 (Option 2 F_rg)", false, "none"}, f.omega6);
  v.quantity({"omega7", "rad/s", "omega of q7 (Option 2 F_rg)", false, "none"}, f.omega7);
  v.quantity({"omega8", "rad/s", "omega of q8 (Option 2 F_rg)", false, "none"}, f.omega8);
  v.quantity({"omega9", "rad/s", "omega of l9 (Option 2 F_rg)", false, "none"}, f.omega9);
  v.quantity({"omega_r1", "rad/s", "omega of l_r1 (Option 1 F_rg = l_r1/l_r2)", false, "none"}, f.omega_r1);
  v.quantity({"omega_r2", "rad/s", "omega of l_r2 (Option 1 F_rg)", false, "none"}, f.omega_r2);
  v.quantity({"omega_a", "rad/s", "omega of l_a (actuator F_a = 1/l_a)", false, "none"}, f.omega_a);
}

// [control.gains] form (the keys of each form follow).
template <class V>
void visitGainFormField(V& v, GainForm& form) {
  v.choice({"form", "1", "piecewise-constant steps or the seed's B.4 parameters", true}, form, gainFormNames());
}

// [control.gains] form = "steps": piecewise-constant gains, mapped onto B.4 by stepSchedule.
struct StepGains {
  std::vector<double> switch_times, a0, a1;
  double K_N = 1;                 // constant, or ...
  std::vector<double> K_N_steps;  // ... switching with a1 (an array)
  double g3 = 0, g4 = 0, a2 = 0;
  bool a2_equals_a0 = false;
};

template <class V, class Steps>
void visitStepGainFields(V& v, Steps& g) {
  v.numbers({"switch_times", "s", "increasing, >= 0; shared by a0, a1 and a switching K_N (a1, K_N: at most 2)"},
            g.switch_times);
  v.numbers({"a0", "rad/rad", "a0 per interval (one more value than switch times)", true}, g.a0);
  v.numbers({"a1", "s", "a1 per interval (one more value than switch times)", true}, g.a1);
  v.scalarOrArray({"K_N", "1", "a number (constant) or an array switching with a1"}, g.K_N, g.K_N_steps, Range::any);
  v.number({"g3", "rad/m", "constant g3 (g2 needs the B.4 form)"}, g.g3, Range::any);
  v.number({"g4", "rad s/m", "constant g4"}, g.g4, Range::any);
  v.number({"a2", "1/s", "constant a2 (with use_integral)"}, g.a2, Range::any);
  v.flag({"a2_equals_a0", "1", "a2 tracks a0(t)"}, g.a2_equals_a0);
}

// [control.gains] form = "B.4": the seed's parameters (GainScheduleParams; docs/gain-schedule.md).
// The /config group records these for both forms (the steps mapped by stepSchedule).
template <class V, class Params>
void visitB4Fields(V& v, Params& p) {
  const Range any = Range::any;
  v.number({"a_o", "rad/rad", "a0 on [0, TGC1)"}, p.a_o, any);
  v.number({"a_o1", "rad/rad", "a0 = a_o1 - m_1 t on [TGC1, TGC2)"}, p.a_o1, any);
  v.number({"m_1", "1/s", "slope of a0 on [TGC1, TGC2)"}, p.m_1, any);
  v.number({"a_o2", "rad/rad", "a0 on [TGC2, TGC3)"}, p.a_o2, any);
  v.number({"a_o3", "rad/rad", "a0 = a_o3 + m_2 t on [TGC3, TGC4)"}, p.a_o3, any);
  v.number({"m_2", "1/s", "slope of a0 on [TGC3, TGC4)"}, p.m_2, any);
  v.number({"a_o4", "rad/rad", "a0 from TGC4"}, p.a_o4, any);
  v.number({"K_N", "1", "K_N on [0, TGC5)"}, p.K_N, any);
  v.number({"K_N1", "1", "K_N on [TGC5, TGC6)"}, p.K_N1, any);
  v.number({"K_N2", "1", "K_N from TGC6"}, p.K_N2, any);
  v.number({"a_1", "s", "a1 on [0, TGC5)"}, p.a_1, any);
  v.number({"a_11", "s", "a1 on [TGC5, TGC6)"}, p.a_11, any);
  v.number({"a_12", "s", "a1 from TGC6"}, p.a_12, any);
  v.number({"g_20", "rad/(m/s^2)", "g2 = g_20 + m_3 t on [TGC1, TGC2) (0 before TGC1 and from TGC4)"}, p.g_20, any);
  v.number({"m_3", "rad/(m/s^2)/s", "slope of g2 on [TGC1, TGC2)"}, p.m_3, any);
  v.number({"g_21", "rad/(m/s^2)", "g2 on [TGC2, TGC7)"}, p.g_21, any);
  v.number({"g_22", "rad/(m/s^2)", "g2 = g_22 - m_4 t on [TGC7, TGC4)"}, p.g_22, any);
  v.number({"m_4", "rad/(m/s^2)/s", "slope of g2 on [TGC7, TGC4)"}, p.m_4, any);
  v.number({"g_3", "rad/m", "g3 on [0, TGC8)"}, p.g_3, any);
  v.number({"g_31", "rad/m", "g3 on [TGC8, TGC9)"}, p.g_31, any);
  v.number({"g_32", "rad/m", "g3 from TGC9"}, p.g_32, any);
  v.number({"g_4", "rad s/m", "g4 on [0, TGC8)"}, p.g_4, any);
  v.number({"g_41", "rad s/m", "g4 on [TGC8, TGC9)"}, p.g_41, any);
  v.number({"g_42", "rad s/m", "g4 from TGC9"}, p.g_42, any);
  v.number({"a_2", "1/s", "constant a2 (E9)"}, p.a_2, any);
  v.flag({"a2_equals_a0", "1", "a2 tracks a0(t) (the seed's a2 = a0)"}, p.a2_equals_a0);
  v.number({"TGC1", "s", "a0 and g2 switch time"}, p.TGC1, any);
  v.number({"TGC2", "s", "a0 and g2 switch time, >= TGC1"}, p.TGC2, any);
  v.number({"TGC3", "s", "a0 switch time, >= TGC2"}, p.TGC3, any);
  v.number({"TGC4", "s", "a0 and g2 switch time, >= TGC3"}, p.TGC4, any);
  v.number({"TGC5", "s", "K_N and a1 switch time"}, p.TGC5, any);
  v.number({"TGC6", "s", "K_N and a1 switch time, >= TGC5"}, p.TGC6, any);
  v.number({"TGC7", "s", "g2 switch time, in [TGC2, TGC4]"}, p.TGC7, any);
  v.number({"TGC8", "s", "g3 and g4 switch time"}, p.TGC8, any);
  v.number({"TGC9", "s", "g3 and g4 switch time, >= TGC8"}, p.TGC9, any);
}

// [output]
template <class V, class Case>
void visitOutputFields(V& v, Case& c) {
  auto& d = c.driver;
  v.number({"dt_out", "s", "output grid t0 + k dt_out (0: t0 and t_final only)"}, d.dt_out, Range::nonNegative);
  v.flag({"sample_steps", "1", "also sample every internal step"}, d.sample_steps);
  v.integer({"chatter_max_events", "1", "chattering guard: events allowed within chatter_window"},
            d.chatter_max_events, 1, kIntMax);
  v.number({"chatter_window", "s", "chattering guard window"}, d.chatter_window, Range::positive);
  v.integer({"max_switches_per_instant", "1", "mode switches allowed at one time"}, d.max_switches_per_instant, 1,
            kIntMax);
  v.number({"eigen_dt", "s", "> 0: Jacobian eigenvalues every eigen_dt in /diagnostics"}, c.eigen_dt,
           Range::nonNegative);
}

// The keys a field list names (the owner of each [solver] key; the docs check).
struct KeyCollector {
  std::set<std::string> keys;
  template <class... Rest>
  void number(const Field& f, Rest&&...) { keys.insert(f.key); }
  template <class... Rest>
  void scaled(const Field& f, Rest&&...) { keys.insert(f.key); }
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
  void path(const Field& f, Rest&&...) { keys.insert(f.key); }
  template <class... Rest>
  void numbers(const Field& f, Rest&&...) { keys.insert(f.key); }
  template <class... Rest>
  void scalarOrArray(const Field& f, Rest&&...) { keys.insert(f.key); }
};

// The [solver] keys the integrator `kind` reads of its own.
template <class V, class Case>
void visitIntegratorFields(V& v, Case& c, SolverKind kind) {
  if (kind == SolverKind::Cvode) visitCvodeFields(v, c.cvode);
  if (kind == SolverKind::Arkode) visitArkodeFields(v, c.arkode);
  if (kind == SolverKind::Rkg) visitRkgFields(v, c);
}

}  // namespace lvsim
