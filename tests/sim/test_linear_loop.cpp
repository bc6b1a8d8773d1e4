// The loop broken at beta_c (sim/linear.*) on the synthetic vehicle: J = A_ol + b c reproduces the
// model's Jacobian, and L(jw) equals the steady-state response of the linear closed loop driven by a
// sinusoid d added to beta_c, measured from the simulation as L = -V/E (V: the fed-back beta_c,
// E = V + d: the actuator input), at 5 frequencies to 1e-6.
#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include "lvsim/sim/linear.hpp"
#include "support/closed_loop_vehicle.hpp"

namespace lvsim {
namespace {

// Fourier coefficient at w of samples v_k = v(k dt) over whole periods (trapezoid = exact for the
// periodic part; a constant offset integrates to zero).
std::complex<double> phasor(const std::vector<double>& v, double w, double dt) {
  std::complex<double> s = 0;
  for (std::size_t k = 0; k < v.size(); ++k) s += v[k] * std::exp(std::complex<double>(0, -w * k * dt));
  return 2.0 * s / static_cast<double>(v.size());
}

TEST(LinearLoop, LoopResponseEqualsTheClosedLoopSimulationDrivenAtBetaC) {
  ClosedLoopVehicle m = test::makeVehicle(test::Case{});
  const Eigen::VectorXd y0 = Eigen::VectorXd::Zero(m.size());
  const LoopLinearization lin = linearizeLoop(m, 0.0, y0);
  const Eigen::MatrixXd& J = lin.J;
  const Eigen::VectorXd& b = lin.loop.B;
  const Eigen::RowVectorXd c = -lin.loop.C;
  EXPECT_LE((lin.loop.A + b * c - J).cwiseAbs().maxCoeff(), 1e-12 * J.cwiseAbs().maxCoeff());
  // Settling: the slowest decaying closed-loop mode (zero eigenvalues: the drift Y, unobservable in beta_c).
  const Eigen::VectorXcd lambda = Eigen::EigenSolver<Eigen::MatrixXd>(J).eigenvalues();
  double sigma = 1e300;
  for (const auto& l : lambda) {
    ASSERT_LE(l.real(), 1e-9) << "the test loop must be stable";
    if (l.real() < -1e-9) sigma = std::min(sigma, -l.real());
  }
  const int n = m.size();
  for (double w : {0.5, 2.0, 3.2, 12.0, 30.0}) {
    // Augmented linear system: x' = J x + b d, d = sin(w t) from the oscillator (s, co).
    const int per = 64;
    const double dt = 2 * M_PI / w / per;
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 2, n + 2);
    M.topLeftCorner(n, n) = J;
    M.block(0, n, n, 1) = b;
    M(n, n + 1) = w, M(n + 1, n) = -w;
    const Eigen::MatrixXd Phi = (M * dt).exp();  // the exact propagator over one sample
    Eigen::VectorXd z = Eigen::VectorXd::Zero(n + 2);
    z(n + 1) = 1.0;  // s = sin(w t), co = cos(w t)
    const long settle = static_cast<long>(std::ceil(30.0 / sigma / dt / per)) * per;  // e^-30 of the slowest mode
    for (long k = 0; k < settle; ++k) z = Phi * z;
    std::vector<double> v, e;
    for (int k = 0; k < 20 * per; ++k) {
      const double vk = c * z.head(n);
      v.push_back(vk), e.push_back(vk + z(n));
      z = Phi * z;
    }
    const std::complex<double> L_sim = -phasor(v, w, dt) / phasor(e, w, dt);
    const std::complex<double> L = loopResponse(lin.loop, w);
    EXPECT_LE(std::abs(L_sim - L), 1e-6 * std::abs(L)) << "w = " << w << ": sim " << L_sim << ", linearize " << L;
  }
}

}  // namespace
}  // namespace lvsim

namespace lvsim {
namespace {

// Mode identification by participation factors: on the synthetic vehicle (bending 12/30/55 rad/s,
// slosh 2.5/3/3.5 rad/s, well separated) each bending and slosh group owns exactly one oscillatory
// closed-loop pole, clearly (share > 0.7), and a diagonal rescaling of the states (units) changes
// neither the labels nor the shares (w_ik v_ki is scale-invariant).
TEST(LinearLoop, ModesIdentifiedByParticipationFactorsIndependentOfStateUnits) {
  ClosedLoopVehicle m = test::makeVehicle(test::Case{});
  const LoopLinearization lin = linearizeLoop(m, 0.0, Eigen::VectorXd::Zero(m.size()));
  const ModeGroups g = modeGroups(m);
  const int ng = static_cast<int>(g.names.size());
  const std::vector<Eigenmode> modes = identifyModes(lin.J, g.of_state, ng);
  for (int grp = g.bending(0); grp <= g.slosh(2); ++grp) {
    int n = 0;
    for (const Eigenmode& e : modes)
      if (e.group == grp && e.lambda.imag() > 0) {
        ++n;
        EXPECT_GT(e.share, 0.7) << g.names[grp];
      }
    EXPECT_EQ(n, 1) << g.names[grp];
  }
  Eigen::VectorXd d(m.size());
  for (int k = 0; k < m.size(); ++k) d(k) = std::pow(10.0, (k * 7) % 5 - 2);  // 1e-2 .. 1e2 (m vs cm vs km)
  const Eigen::MatrixXd Js = d.cwiseInverse().asDiagonal() * lin.J * d.asDiagonal();
  const std::vector<Eigenmode> scaled = identifyModes(Js, g.of_state, ng);
  ASSERT_EQ(scaled.size(), modes.size());
  for (std::size_t i = 0; i < modes.size(); ++i) {
    EXPECT_EQ(scaled[i].group, modes[i].group) << i;
    EXPECT_NEAR(scaled[i].share, modes[i].share, 1e-6) << i;  // exact in exact arithmetic; the rest is the eigensolver rounding
    EXPECT_LE(std::abs(scaled[i].lambda - modes[i].lambda), 1e-6 * std::max(1.0, std::abs(modes[i].lambda))) << i;
  }
}

}  // namespace
}  // namespace lvsim
