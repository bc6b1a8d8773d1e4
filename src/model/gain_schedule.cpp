#include "lvsim/model/gain_schedule.hpp"

#include "lvsim/model/format.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace lvsim {
namespace {

std::string num(double v) { return formatNumber(v, 12); }

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("gain schedule: " + what); }

using Named = std::pair<const char*, double>;

std::vector<Named> switchTimes(const GainScheduleParams& p) {
  return {{"TGC1", p.TGC1}, {"TGC2", p.TGC2}, {"TGC3", p.TGC3}, {"TGC4", p.TGC4}, {"TGC5", p.TGC5},
          {"TGC6", p.TGC6}, {"TGC7", p.TGC7}, {"TGC8", p.TGC8}, {"TGC9", p.TGC9}};
}

void validate(const GainScheduleParams& p) {
  const std::vector<Named> values = {
      {"a_o", p.a_o},   {"a_o1", p.a_o1}, {"m_1", p.m_1},   {"a_o2", p.a_o2}, {"a_o3", p.a_o3},
      {"m_2", p.m_2},   {"a_o4", p.a_o4}, {"K_N", p.K_N},   {"K_N1", p.K_N1}, {"K_N2", p.K_N2},
      {"a_1", p.a_1},   {"a_11", p.a_11}, {"a_12", p.a_12}, {"g_20", p.g_20}, {"m_3", p.m_3},
      {"g_21", p.g_21}, {"g_22", p.g_22}, {"m_4", p.m_4},   {"g_3", p.g_3},   {"g_31", p.g_31},
      {"g_32", p.g_32}, {"g_4", p.g_4},   {"g_41", p.g_41}, {"g_42", p.g_42}, {"a_2", p.a_2}};
  for (const auto& [name, v] : values)
    if (!std::isfinite(v)) fail(std::string(name) + " = " + num(v) + " is not finite");
  for (const auto& [name, v] : switchTimes(p))
    if (std::isnan(v) || v < 0) fail(std::string(name) + " = " + num(v) + " s must be >= 0 (+inf: never)");
  const std::vector<std::pair<Named, Named>> order = {
      {{"TGC1", p.TGC1}, {"TGC2", p.TGC2}}, {{"TGC2", p.TGC2}, {"TGC3", p.TGC3}},
      {{"TGC3", p.TGC3}, {"TGC4", p.TGC4}}, {{"TGC2", p.TGC2}, {"TGC7", p.TGC7}},
      {{"TGC7", p.TGC7}, {"TGC4", p.TGC4}}, {{"TGC5", p.TGC5}, {"TGC6", p.TGC6}},
      {{"TGC8", p.TGC8}, {"TGC9", p.TGC9}}};
  for (const auto& [lo, hi] : order)
    if (!(lo.second <= hi.second))
      fail(std::string(lo.first) + " = " + num(lo.second) + " s must be <= " + hi.first + " = " +
           num(hi.second) + " s");
}

PiecewiseAffine constantSteps(double t1, double t2, double v0, double v1, double v2) {
  return {{t1, t2}, {v0, v1, v2}, {0, 0, 0}};
}

}  // namespace

std::size_t PiecewiseAffine::piece(double t, bool left) const {
  for (std::size_t k = 0; k < bounds.size(); ++k)
    if (left ? t <= bounds[k] : t < bounds[k]) return k;
  return bounds.size();
}

double PiecewiseAffine::value(double t, bool left) const {
  const std::size_t k = piece(t, left);
  return c1[k] == 0 ? c0[k] : c0[k] + c1[k] * t;  // constant pieces exact even at t = +inf
}

double PiecewiseAffine::scale(double t, bool left) const {
  const std::size_t k = piece(t, left);
  return std::abs(c0[k]) + std::abs(c1[k] * t);
}

GainSchedule::GainSchedule(const GainScheduleParams& p) : p_(p) {
  validate(p_);
  a0_ = {{p.TGC1, p.TGC2, p.TGC3, p.TGC4}, {p.a_o, p.a_o1, p.a_o2, p.a_o3, p.a_o4}, {0, -p.m_1, 0, p.m_2, 0}};
  g2_ = {{p.TGC1, p.TGC2, p.TGC7, p.TGC4}, {0, p.g_20, p.g_21, p.g_22, 0}, {0, p.m_3, 0, -p.m_4, 0}};
  K_N_ = constantSteps(p.TGC5, p.TGC6, p.K_N, p.K_N1, p.K_N2);
  a1_ = constantSteps(p.TGC5, p.TGC6, p.a_1, p.a_11, p.a_12);
  g3_ = constantSteps(p.TGC8, p.TGC9, p.g_3, p.g_31, p.g_32);
  g4_ = constantSteps(p.TGC8, p.TGC9, p.g_4, p.g_41, p.g_42);
}

Gains GainSchedule::at(double t, bool left) const {
  const double a0 = a0_.value(t, left);
  return {a0,
          a1_.value(t, left),
          p_.a2_equals_a0 ? a0 : p_.a_2,
          K_N_.value(t, left),
          g2_.value(t, left),
          g3_.value(t, left),
          g4_.value(t, left)};
}

Gains GainSchedule::evaluate(double t) const { return at(t, false); }
Gains GainSchedule::leftLimit(double t) const { return at(t, true); }

std::vector<double> GainSchedule::breakpoints() const {
  std::vector<double> b;
  for (const auto& [name, v] : switchTimes(p_))
    if (std::isfinite(v)) b.push_back(v);
  std::sort(b.begin(), b.end());
  b.erase(std::unique(b.begin(), b.end()), b.end());
  return b;
}

std::vector<std::string> GainSchedule::jumps() const {
  struct Scheduled {
    const char* name;
    const PiecewiseAffine* g;
  };
  std::vector<Scheduled> gains = {{"a_o", &a0_}, {"a_1", &a1_}, {"K_N", &K_N_},
                                  {"g_2", &g2_}, {"g_3", &g3_}, {"g_4", &g4_}};
  if (p_.a2_equals_a0) gains.insert(gains.begin() + 1, {"a_2 (= a_o)", &a0_});
  std::vector<std::string> out;
  for (double tb : breakpoints()) {
    std::string at;
    for (const auto& [name, v] : switchTimes(p_))
      if (v == tb) at += (at.empty() ? "" : "=") + std::string(name);
    for (const auto& [name, g] : gains) {
      const double l = g->value(tb, true), r = g->value(tb, false);
      // A schedule meant to be continuous (e.g. a_o1 = a_o + m_1 TGC1) differs only by rounding.
      const double tol = 8 * std::numeric_limits<double>::epsilon() * (g->scale(tb, true) + g->scale(tb, false));
      if (std::abs(r - l) > tol)
        out.push_back("t = " + num(tb) + " s (" + at + "): " + name + " jumps " + num(l) + " -> " + num(r));
    }
  }
  return out;
}

GainScheduleParams stepSchedule(const StepGain& a0, const StepGain& a1, const StepGain& K_N) {
  auto check = [](const StepGain& s, const char* name, std::size_t maxSwitches) {
    if (s.values.size() != s.switch_times.size() + 1)
      fail(std::string(name) + ": " + std::to_string(s.values.size()) + " values for " +
           std::to_string(s.switch_times.size()) + " switch times (need one more value than times)");
    if (s.switch_times.size() > maxSwitches)
      fail(std::string(name) + ": " + std::to_string(s.switch_times.size()) + " switch times, B.4 allows " +
           std::to_string(maxSwitches));
    for (std::size_t k = 0; k < s.switch_times.size(); ++k) {
      const double t = s.switch_times[k];
      if (!(std::isfinite(t) && t >= 0 && (k == 0 || t > s.switch_times[k - 1])))
        fail(std::string(name) + ": switch time " + num(t) + " s must be finite, >= 0 and increasing");
    }
  };
  check(a0, "a0", 4);
  check(a1, "a1", 2);
  check(K_N, "K_N", 2);
  if (!K_N.switch_times.empty() && K_N.switch_times != a1.switch_times)
    fail("K_N must be constant or switch at a1's times (both use TGC5/TGC6)");
  // The value on piece k, the last value repeating; the k-th switch time, +inf when unused.
  auto v = [](const StepGain& s, std::size_t k) { return s.values[std::min(k, s.values.size() - 1)]; };
  auto t = [](const StepGain& s, std::size_t k) {
    return k < s.switch_times.size() ? s.switch_times[k] : GainScheduleParams::never;
  };
  GainScheduleParams p;
  p.a_o = v(a0, 0); p.a_o1 = v(a0, 1); p.a_o2 = v(a0, 2); p.a_o3 = v(a0, 3); p.a_o4 = v(a0, 4);
  p.TGC1 = t(a0, 0); p.TGC2 = t(a0, 1); p.TGC3 = t(a0, 2); p.TGC4 = t(a0, 3); p.TGC7 = p.TGC4;
  p.a_1 = v(a1, 0); p.a_11 = v(a1, 1); p.a_12 = v(a1, 2);
  p.K_N = v(K_N, 0); p.K_N1 = v(K_N, 1); p.K_N2 = v(K_N, 2);
  p.TGC5 = t(a1, 0); p.TGC6 = t(a1, 1);
  return p;
}

}  // namespace lvsim
