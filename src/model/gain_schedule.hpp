#pragma once
// The seed's gain schedule (Appendix B.4; notes E9, E22, §5). Pieces are affine in absolute flight
// time t exactly as printed; continuity between pieces is not enforced, only reported (jumps()).
#include <limits>
#include <string>
#include <vector>

namespace lvsim {

// Gains at one time. a0 rad/rad, a1 s, a2 1/s, K_N -, g2 rad/(m/s^2), g3 rad/m, g4 rad s/m.
struct Gains {
  double a0, a1, a2, K_N, g2, g3, g4;
};

struct GainScheduleParams {
  static constexpr double never = std::numeric_limits<double>::infinity();
  // a_o on [0,TGC1); a_o1 - m_1 t on [TGC1,TGC2); a_o2 on [TGC2,TGC3); a_o3 + m_2 t on [TGC3,TGC4);
  // a_o4 from TGC4.
  double a_o = 0, a_o1 = 0, m_1 = 0, a_o2 = 0, a_o3 = 0, m_2 = 0, a_o4 = 0;
  // K_N and a_1: initial on [0,TGC5), then K_N1/a_11 on [TGC5,TGC6), K_N2/a_12 from TGC6.
  double K_N = 1, K_N1 = 1, K_N2 = 1;
  double a_1 = 0, a_11 = 0, a_12 = 0;
  // g_2: 0 before TGC1 and from TGC4; g_20 + m_3 t on [TGC1,TGC2); g_21 on [TGC2,TGC7);
  // g_22 - m_4 t on [TGC7,TGC4).
  double g_20 = 0, m_3 = 0, g_21 = 0, g_22 = 0, m_4 = 0;
  // g_3, g_4: initial on [0,TGC8), then g_31/g_41 on [TGC8,TGC9), g_32/g_42 from TGC9.
  double g_3 = 0, g_31 = 0, g_32 = 0;
  double g_4 = 0, g_41 = 0, g_42 = 0;
  // a2 (E9): the seed's "a2 = a0" choice tracks a_o(t); otherwise the constant a_2.
  bool a2_equals_a0 = false;
  double a_2 = 0;
  // Switch times (s); +infinity: never.
  double TGC1 = never, TGC2 = never, TGC3 = never, TGC4 = never, TGC5 = never;
  double TGC6 = never, TGC7 = never, TGC8 = never, TGC9 = never;
};

// One scheduled gain: value c0[k] + c1[k] t on [bounds[k-1], bounds[k]) (bounds non-decreasing).
struct PiecewiseAffine {
  std::vector<double> bounds, c0, c1;
  // left = false: the value at t (pieces closed on the left); left = true: the limit from below.
  double value(double t, bool left = false) const;
  // Rounding scale of the value at t, |c0| + |c1 t| of the active piece.
  double scale(double t, bool left) const;

 private:
  std::size_t piece(double t, bool left) const;
};

class GainSchedule {
 public:
  // Throws std::invalid_argument naming the offending value or pair: a gain or slope not finite;
  // a TGC NaN or < 0; or TGC1 <= TGC2 <= TGC3 <= TGC4, TGC2 <= TGC7 <= TGC4, TGC5 <= TGC6,
  // TGC8 <= TGC9 violated.
  explicit GainSchedule(const GainScheduleParams& p);

  Gains evaluate(double t) const;   // right-continuous: at a TGC the new piece applies
  Gains leftLimit(double t) const;  // limit from below (the old piece's formula at t)
  std::vector<double> breakpoints() const;  // finite TGC times, sorted, unique
  // One line per gain that jumps at a breakpoint, e.g. "t = 105 s (TGC1): a_o jumps 0.9 -> 0.45".
  std::vector<std::string> jumps() const;
  const GainScheduleParams& params() const { return p_; }

 private:
  Gains at(double t, bool left) const;
  GainScheduleParams p_;
  PiecewiseAffine a0_, a1_, K_N_, g2_, g3_, g4_;
};

// A piecewise-constant gain: values[0] before switch_times[0], values[k] from switch_times[k-1].
struct StepGain {
  std::vector<double> switch_times;
  std::vector<double> values;
};

// Maps step gains onto B.4: a0 (<= 4 switches) onto a_o..a_o4 via TGC1..TGC4 with m_1 = m_2 = 0;
// a1 and K_N (<= 2 switches; K_N constant or switching with a1) via TGC5/TGC6. Unused switch times
// are +infinity, unused pieces repeat the last value; TGC7 = TGC4; g2, g3, g4 and a2 are left 0.
// Throws std::invalid_argument on a size mismatch, too many switches, or times not increasing, >= 0.
GainScheduleParams stepSchedule(const StepGain& a0, const StepGain& a1, const StepGain& K_N = {{}, {1.0}});

}  // namespace lvsim
