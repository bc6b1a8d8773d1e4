#include "lvsim/model/slosh.hpp"

#include "lvsim/model/format.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace lvsim {
namespace {

std::string num(double v) { return formatNumber(v, 10); }

void validateTank(const SloshTank& t) {
  const auto positive = [](double v, const char* what) {
    if (!std::isfinite(v) || v <= 0)
      throw std::invalid_argument(std::string("slosh tank ") + what + " must be finite and > 0, got " +
                                  num(v));
  };
  positive(t.R, "radius R");
  positive(t.length, "length");
  positive(t.rho, "liquid density rho");
  if (!std::isfinite(t.x_bottom)) throw std::invalid_argument("slosh tank x_bottom is not finite");
}

void requireNotOverfull(const SloshTank& t, double h) {
  if (h > t.length)
    throw std::invalid_argument("slosh tank overfull: liquid height " + num(h) + " m exceeds tank length " +
                                num(t.length) + " m");
}

}  // namespace

double liquidHeight(const SloshTank& tank, double m_F) {
  validateTank(tank);
  if (!std::isfinite(m_F) || m_F < 0)
    throw std::invalid_argument("slosh liquid mass must be finite and >= 0, got " + num(m_F));
  const double h = m_F / (tank.rho * M_PI * tank.R * tank.R);
  requireNotOverfull(tank, h);
  return h;
}

SloshParameters sloshModel(const SloshTank& tank, double h, double a) {
  validateTank(tank);
  if (!std::isfinite(h)) throw std::invalid_argument("slosh liquid height is not finite");
  if (!std::isfinite(a) || a <= 0)
    throw std::invalid_argument("slosh axial acceleration a must be finite and > 0, got " + num(a));
  requireNotOverfull(tank, h);
  SloshParameters s;
  s.x_liquid_cg = s.x_s = s.x_0 = tank.x_bottom;
  if (h <= 0) return s;
  const double R = tank.R, u = kXi1 * h / R, th = std::tanh(u);
  s.h = h;
  s.m_F = tank.rho * M_PI * R * R * h;
  s.x_liquid_cg = tank.x_bottom + h / 2;
  s.omega_1 = std::sqrt(a * kXi1 / R * th);
  s.m_1 = s.m_F * 2 * th / (u * (kXi1 * kXi1 - 1));
  s.H_1 = h / 2 - (2 * R / kXi1) * std::tanh(u / 2);
  s.x_s = s.x_liquid_cg + s.H_1;
  s.m_0 = s.m_F - s.m_1;  // > 0: m_1 / m_F <= 2 / (xi_1^2 - 1) = 0.84
  // Relative to the liquid CG: m_0 (x_0 - x_cg) + m_1 H_1 = 0.
  s.x_0 = s.x_liquid_cg - s.m_1 * s.H_1 / s.m_0;
  return s;
}

SloshParameters sloshModelFromMass(const SloshTank& tank, double m_F, double a) {
  return sloshModel(tank, liquidHeight(tank, m_F), a);
}

}  // namespace lvsim
