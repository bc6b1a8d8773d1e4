#include "lvsim/sim/trim.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "lvsim/model/format.hpp"

namespace lvsim {

namespace {

std::string trimMessage(const std::string& flag, double t, const std::string& worst, double value,
                        const std::string& detail) {
  std::string m = "trim failed at t = " + formatNumber(t, 10) + " s: " + flag;
  if (!detail.empty()) m += ": " + detail;
  if (!worst.empty()) m += "; worst scaled residual: d(" + worst + ")/dt = " + formatNumber(value, 3);
  return m;
}

// Unknowns = equations = the states not fixed by the trim kind or the gimbal stop.
std::vector<int> trimIndices(const ClosedLoopVehicle& m, const TrimSpec& spec) {
  std::set<int> fixed;
  if (spec.kind == TrimKind::Drift) fixed.insert({kY, kDof + kY});
  if (m.gimbalMode() != GimbalMode::Free) fixed.insert({kBeta, kDof + kBeta});
  std::vector<int> idx;
  for (int i = 0; i < m.size(); ++i)
    if (!fixed.count(i)) idx.push_back(i);
  return idx;
}

// The state with the unknowns at zero: the given drift and drift rate, beta on the stop if held.
Eigen::VectorXd baseState(const ClosedLoopVehicle& m, const TrimSpec& spec, double beta_max) {
  Eigen::VectorXd y = Eigen::VectorXd::Zero(m.size());
  if (spec.kind == TrimKind::Drift) y(kY) = spec.drift, y(kDof + kY) = spec.drift_rate;
  y(kBeta) = stopSide(m.gimbalMode()) * beta_max;
  return y;
}

// F(u) = ydot(idx) at y = base with y(idx) = u, at the frozen time t.
struct TrimEquations {
  ClosedLoopVehicle& m;
  double t;
  std::vector<int> idx;
  Eigen::VectorXd base;
  Eigen::VectorXd y, ydot;
  Eigen::MatrixXd Jfull;

  const Eigen::VectorXd& state(const Eigen::VectorXd& u) {
    y = base;
    y(idx) = u;
    return y;
  }
  void residual(const Eigen::VectorXd& u, Eigen::VectorXd& F) {
    state(u);
    ydot.resize(m.size());
    m.rhs(t, y.data(), ydot.data());
    F = ydot(idx);
  }
  void jacobian(const Eigen::VectorXd& u, Eigen::MatrixXd& J) {
    state(u);
    m.jacobian(t, y.data(), Jfull);
    J = Jfull(idx, idx);
  }
};

// Ruiz equilibration D_r A D_c (max-norm of every row and column -> 1): a scale-free rank test for
// a Jacobian whose entries mix rad, m, s and filter units.
void equilibrate(const Eigen::MatrixXd& A, Eigen::VectorXd& dr, Eigen::VectorXd& dc) {
  dr = Eigen::VectorXd::Ones(A.rows()), dc = Eigen::VectorXd::Ones(A.cols());
  for (int pass = 0; pass < 30; ++pass) {
    const Eigen::MatrixXd S = dr.asDiagonal() * A * dc.asDiagonal();
    for (Eigen::Index i = 0; i < S.rows(); ++i) {
      const double r = S.row(i).cwiseAbs().maxCoeff();
      if (r > 0) dr(i) /= std::sqrt(r);
    }
    for (Eigen::Index j = 0; j < S.cols(); ++j) {
      const double c = S.col(j).cwiseAbs().maxCoeff();
      if (c > 0) dc(j) /= std::sqrt(c);
    }
  }
}

// One Newton step from u0 by an equilibrated full-pivot LU, with the rank test.
Eigen::VectorXd directSolve(TrimEquations& eq, const TrimSpec& spec, const Eigen::VectorXd& u0) {
  Eigen::VectorXd F;
  Eigen::MatrixXd J;
  eq.residual(u0, F);
  eq.jacobian(u0, J);
  Eigen::VectorXd dr, dc;
  equilibrate(J, dr, dc);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(dr.asDiagonal() * J * dc.asDiagonal());
  lu.setThreshold(1e-11);
  if (!lu.isInvertible()) {
    const Eigen::VectorXd k = lu.kernel().col(0);
    Eigen::Index i;
    k.cwiseAbs().maxCoeff(&i);
    const std::string name = eq.m.stateNames()[eq.idx[i]];
    throw TrimError("singular", "singular", eq.t, "", 0,
                    std::string("no isolated ") + toString(spec.kind) + " equilibrium: the Jacobian has rank " +
                        std::to_string(lu.rank()) + " of " + std::to_string(J.rows()) + ", " + name +
                        " is undetermined");
  }
  return u0 - dc.asDiagonal() * lu.solve(dr.asDiagonal() * F);
}

// Unknown scales: the magnitude of the linear trim (floor 1e-10 in SI units, far below any trim
// value); residual scales: the largest term J_ij D_j balancing in equation i.
void trimScales(const Eigen::MatrixXd& J, const Eigen::VectorXd& u_lin, Eigen::VectorXd& uscale,
                Eigen::VectorXd& fscale) {
  const Eigen::VectorXd D = u_lin.cwiseAbs().cwiseMax(1e-10);
  uscale = D.cwiseInverse();
  fscale.resize(J.rows());
  for (Eigen::Index i = 0; i < J.rows(); ++i) {
    const double term = (J.row(i).cwiseAbs() * D.asDiagonal()).maxCoeff();
    fscale(i) = term > 0 ? 1.0 / term : 1.0;
  }
}

TrimEquations equationsFor(ClosedLoopVehicle& m, double t, const TrimSpec& spec, double beta_max) {
  return TrimEquations{m, t, trimIndices(m, spec), baseState(m, spec, beta_max), {}, {}, {}};
}

// KINSOL from u_start in the model's current mode.
KinsolResult solveInMode(TrimEquations& eq, const TrimSpec& spec, const Eigen::VectorXd& u_start) {
  const Eigen::VectorXd u_lin = directSolve(eq, spec, u_start);  // for the scales (and the rank test)
  Eigen::MatrixXd J;
  eq.jacobian(u_lin, J);
  Eigen::VectorXd uscale, fscale;
  trimScales(J, u_lin, uscale, fscale);
  NonlinearSystem sys;
  sys.size = static_cast<int>(eq.idx.size());
  sys.residual = [&eq](const Eigen::VectorXd& u, Eigen::VectorXd& F) { eq.residual(u, F); };
  sys.jacobian = [&eq](const Eigen::VectorXd& u, Eigen::MatrixXd& Jm) { eq.jacobian(u, Jm); };
  KinsolSolver solver(std::move(sys), spec.kinsol);
  return solver.solve(u_start, uscale, fscale);
}

// The mode the trim's state calls for (held on a stop beyond beta_max, aero table above alpha_up),
// or -100 if the current one is consistent.
int wantedMode(ClosedLoopVehicle& m, const StopConfig& stop, const AeroConfig& aero, double t,
               const Eigen::VectorXd& y, double alpha) {
  int side = stopSide(m.gimbalMode());
  bool table = m.aeroTableActive();
  if (stop.enabled && side == 0 && std::abs(y(kBeta)) > stop.beta_max) side = y(kBeta) > 0 ? 1 : -1;
  if (stop.enabled && side != 0 && side * m.freeGimbalAcceleration(t, y.data(), side) + stop.release_eps < 0) side = 0;
  if (aero.nonlinear && !table && std::abs(alpha) > aero.alpha_up) table = true;
  if (aero.nonlinear && table && std::abs(alpha) < aero.alpha_down) table = false;
  const int want = side + (table ? 3 : 0);
  return want == m.mode() ? -100 : want;
}

// Why no mode is consistent: the two modes the trim alternates between.
std::string modeConflict(int mode, int want) {
  auto side = [](int m) { return m >= 2 ? m - 3 : m; };
  if (side(mode) != side(want))
    return "the free trim lies beyond the gimbal stop, and held on the stop the engine is pulled off it "
           "(no trim: the engine cannot balance this wind)";
  return "alpha of the linear-aero trim is above alpha_up, that of the table trim below alpha_down";
}

}  // namespace

const char* toString(TrimKind k) { return k == TrimKind::Full ? "full" : "drift"; }

TrimError::TrimError(std::string reason, std::string flag, double t, std::string worst, double worst_value,
                     const std::string& detail)
    : std::runtime_error(trimMessage(flag, t, worst, worst_value, detail)),
      reason_(std::move(reason)),
      flag_(std::move(flag)),
      t_(t),
      worst_(std::move(worst)),
      worst_value_(worst_value) {}

Eigen::VectorXd linearTrimState(ClosedLoopVehicle& model, double t, const TrimSpec& spec) {
  TrimEquations eq = equationsFor(model, t, spec, model.stopConfig().beta_max);
  const Eigen::VectorXd u1 = directSolve(eq, spec, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(eq.idx.size())));
  return eq.state(directSolve(eq, spec, u1));  // one step of iterative refinement
}

TrimResult trimAt(ClosedLoopVehicle& model, double t, const TrimSpec& spec) {
  const StopConfig& stop = model.stopConfig();
  const AeroConfig& aero = model.aeroConfig();
  model.setMode(0);
  std::set<int> visited;
  TrimResult r;
  r.t = t;
  Eigen::VectorXd y_prev;
  for (;;) {
    visited.insert(model.mode());
    TrimEquations eq = equationsFor(model, t, spec, stop.beta_max);
    const Eigen::VectorXd u_start = y_prev.size() ? Eigen::VectorXd(y_prev(eq.idx)) : Eigen::VectorXd::Zero(eq.idx.size());
    r.kinsol = solveInMode(eq, spec, u_start);
    ++r.solves;
    const std::vector<std::string> names = model.stateNames();
    r.worst = r.kinsol.worst >= 0 ? names[eq.idx[r.kinsol.worst]] : "";
    if (!r.kinsol.converged)
      throw TrimError("kinsol", r.kinsol.flag_name, t, r.worst, r.kinsol.fnorm, r.kinsol.detail);
    r.y = eq.state(r.kinsol.u);
    const Outputs out = model.outputs(t, r.y.data());
    const int want = wantedMode(model, stop, aero, t, r.y, out.alpha);
    if (want == -100) break;
    if (visited.count(want)) throw TrimError("mode", "no consistent mode", t, "", 0, modeConflict(model.mode(), want));
    model.setMode(want);
    y_prev = r.y;
  }
  r.mode = model.mode();
  r.outputs = model.outputs(t, r.y.data());
  Eigen::VectorXd ydot(model.size());
  model.rhs(t, r.y.data(), ydot.data());
  r.Y_ddot = spec.kind == TrimKind::Drift ? ydot(kDof + kY) : 0.0;
  return r;
}

Eigen::VectorXd trimInitialState(ClosedLoopVehicle& model, double t0, const std::string& init) {
  TrimSpec spec;
  if (init == "trim") {
    spec.kind = TrimKind::Full;
  } else if (init != "trim-drift") {
    throw std::invalid_argument("--init: unknown value '" + init + "' (trim, trim-drift)");
  }
  return trimAt(model, t0, spec).y;
}

}  // namespace lvsim
