#pragma once
// The case -> problem wiring (what `lvsim run`, the tests and studies share): vehicle -> Data
// Program -> coefficient tables, wind angle -> the closed-loop model, its initial state and span.
// No files: the vehicle comes as a VehicleDescription (io reads it), the wind as a source of
// alpha_w along the Data Program's trajectory (io builds it from the case's [wind] table).
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "lvsim/model/closed_loop.hpp"
#include "lvsim/model/data_program.hpp"
#include "lvsim/model/vehicle.hpp"
#include "lvsim/model/wind.hpp"
#include "lvsim/sim/sim_case.hpp"

namespace lvsim {

// A case that cannot be built: `key` names the case key ("initial.phi", "" for the case as a
// whole), or the vehicle when in_vehicle (the Data Program failed on it).
class CaseError : public std::invalid_argument {
 public:
  CaseError(bool in_vehicle, std::string key, const std::string& what)
      : std::invalid_argument(what), in_vehicle_(in_vehicle), key_(std::move(key)) {}
  bool inVehicle() const { return in_vehicle_; }
  const std::string& key() const { return key_; }

 private:
  bool in_vehicle_;
  std::string key_;
};

// alpha_w with knots at `times` (and whatever breakpoints the profile adds) along traj; sets a
// one-line description. An empty source means calm.
using WindAngleSource = std::function<Table1D(const ReferenceTrajectory& traj, const std::vector<double>& times,
                                              std::string& description)>;

struct Problem {
  DataProgramResult data;
  std::unique_ptr<ClosedLoopVehicle> model;
  Eigen::VectorXd y0;
  double t0 = 0, t_final = 0;
  std::string wind_description;
};

// The reference trajectory the wind angle is evaluated along: the vehicle's nodes (r.trajectory).
ReferenceTrajectory trajectoryOf(const DataProgramResult& r);

// Throws CaseError on anything inconsistent; the wind source's own exceptions pass through.
Problem buildProblem(const SimCase& c, const VehicleDescription& vehicle, const WindAngleSource& wind = {});
// The same on the case's Data Program computed beforehand (same vehicle and variant): a study
// computes it once and shares it across its runs.
Problem buildProblem(const SimCase& c, DataProgramResult data, const WindAngleSource& wind = {});

}  // namespace lvsim
