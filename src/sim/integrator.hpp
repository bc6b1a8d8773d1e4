#pragma once
// One Integrator interface for every integration method (SciML's algorithm, Cantera's integrator
// factory): solve() takes the model, the initial state and the driver settings, feeds one
// Observer and returns one Solution (HybridResult: status ok/failed, flag, time, worst components,
// statistics, events), failures returned, never thrown. The factory knows "cvode-bdf",
// "cvode-adams", "arkode:TABLE" (any ARKODE built-in table, see arkodeTables()) and "rkg"; a
// user's own integrator is added with registerIntegrator().
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "lvsim/model/hybrid_system.hpp"
#include "lvsim/solvers/arkode_integrator.hpp"
#include "lvsim/solvers/cvode_integrator.hpp"
#include "lvsim/solvers/hybrid_driver.hpp"
#include "lvsim/solvers/rkg.hpp"

namespace lvsim {

using Solution = HybridResult;

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual std::string name() const = 0;
  // Integrates over [drv.t0, drv.t_final] from y0 in the model's current mode. Invalid options
  // throw std::invalid_argument; integration failures come back in the Solution.
  virtual Solution solve(HybridOde& model, const Eigen::VectorXd& y0, const DriverOptions& drv, Observer* obs) = 0;
};

// The options every built-in integrator reads (each its own part).
struct IntegratorSettings {
  CvodeOptions cvode;
  ArkodeOptions arkode;
  RkgOptions rkg;
};

using IntegratorFactory =
    std::function<std::unique_ptr<Integrator>(const std::string& name, const IntegratorSettings& settings)>;

// An unknown name: std::invalid_argument "unknown integrator 'NAME' (known: ...)". For
// "arkode:TABLE" the table name replaces settings.arkode.table; an unknown table is an error
// naming it. Registered names take precedence over nothing: a built-in name cannot be replaced.
std::unique_ptr<Integrator> makeIntegrator(const std::string& name, const IntegratorSettings& settings);
void registerIntegrator(const std::string& name, IntegratorFactory factory);
// Built-in and registered names ("arkode:TABLE" stands for the family).
std::vector<std::string> integratorNames();

}  // namespace lvsim
