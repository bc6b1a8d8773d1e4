#include "lvsim/cli/cmd_wind.hpp"

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

#include "lvsim/cli/validators.hpp"
#include "lvsim/cli/verbosity.hpp"
#include "lvsim/io/errors.hpp"
#include "lvsim/io/input_limits.hpp"
#include "lvsim/io/output_file.hpp"
#include "lvsim/io/output_provenance.hpp"
#include "lvsim/io/vehicle_toml.hpp"
#include "lvsim/io/wind_io.hpp"
#include "lvsim/io/wind_output.hpp"
#include "lvsim/model/format.hpp"

namespace lvsim {

namespace {

struct WindOptions {
  std::string profile, kind, envelope = "annual", trigger = "max_qalpha", plane = "pitch";
  std::string trajectory, vehicle, interp = "linear", what, out, h5;
  double h_ref_km = std::nan(""), azimuth = std::nan(""), dt = 0.0;
  int sign = 1;
};

std::vector<double> sampleTimes(const ReferenceTrajectory& tr, double dt) {
  if (dt <= 0) return tr.altitude.x();
  std::vector<double> t;
  const double n = std::floor((tr.tEnd() - tr.tBegin()) / dt + 1e-9);
  if (!(n < kMaxOutputSamples))  // also catches an overflowing count
    throw InputError("--dt", "", 0, formatNumber(dt, 6) + " s gives " + formatNumber(n + 1, 6) +
                                      " samples (limit " + formatNumber(kMaxOutputSamples, 6) + ")");
  for (long i = 0; i <= static_cast<long>(n); ++i) t.push_back(tr.tBegin() + static_cast<double>(i) * dt);
  if (tr.tEnd() - t.back() > 1e-9) t.push_back(tr.tEnd());
  return t;
}

// The reference trajectory of a vehicle description: its tables at the Data Program nodes.
ReferenceTrajectory vehicleTrajectory(const std::string& file, Interp interp) {
  const VehicleDescription v = readVehicleToml(file);
  std::vector<double> h, V, M, q, chi;
  for (double t : v.nodes) {
    h.push_back(v.altitude(t)), V.push_back(v.V(t)), M.push_back(v.mach(t)), q.push_back(v.q(t));
    chi.push_back(v.chi_c(t));
  }
  return ReferenceTrajectory::fromColumns(v.nodes, h, V, M, q, chi, interp);
}

void runWind(const WindOptions& o, const ProvenanceAttrs& prov) {
  WindCase c;
  const bool csv = o.profile.size() >= 4 && o.profile.compare(o.profile.size() - 4, 4, ".csv") == 0;
  c.kind = !o.kind.empty() ? o.kind : csv ? "measured" : "synthetic";
  c.profile_file = o.profile;
  c.envelope = o.envelope;
  c.trigger = parseWindTrigger(o.trigger);
  c.plane = parseWindPlane(o.plane);
  c.h_ref = 1000.0 * o.h_ref_km;
  c.azimuth_deg = o.azimuth;
  c.sign = o.sign;
  if (c.kind != "none" && c.profile_file.empty()) throw std::invalid_argument("--profile is required");

  std::optional<ReferenceTrajectory> traj;
  const Interp interp = o.interp == "cubic" ? Interp::Cubic : Interp::Linear;
  if (!o.trajectory.empty() && !o.vehicle.empty()) throw std::invalid_argument("give --trajectory or --vehicle, not both");
  if (!o.trajectory.empty()) traj = readTrajectoryCsv(o.trajectory, interp);
  if (!o.vehicle.empty()) traj = vehicleTrajectory(o.vehicle, interp);
  const WindSpec spec = readWindSpec(c);
  const WindSetup s = buildWindSetup(spec, traj ? &*traj : nullptr);
  if (s.placeholder && verbosity() != Verbosity::quiet)
    std::cerr << "lvsim wind: WARNING: " << c.profile_file << " is flagged placeholder (not criteria data)\n";

  const std::string what = !o.what.empty() ? o.what : traj ? "alpha" : "profile";
  std::vector<std::string> comments{"lvsim wind: " + s.description};
  std::optional<AtomicTextFile> file;
  if (!o.out.empty()) file.emplace(o.out);
  std::ostream& os = file ? file->stream() : std::cout;
  if (what == "profile") {
    writeWindProfileCsv(os, s.profile, comments);
    if (!o.h5.empty()) writeWindH5(o.h5, s, nullptr, nullptr, prov);
  } else {
    if (!traj) throw std::invalid_argument("--what alpha needs --trajectory or --vehicle");
    const WindExcitation w = makeWindExcitation(spec, s, *traj);
    comments.push_back("plane " + toString(c.plane) + ", sign " + std::to_string(o.sign) +
                       "; alpha_w = atan2(V_w cos chi_c, V - V_w sin chi_c) (pitch), atan2(V_w, V) (yaw)");
    const Table1D alpha = w.alphaWTable(sampleTimes(*traj, o.dt));
    writeAlphaWCsv(os, w, alpha, comments);
    if (!o.h5.empty()) writeWindH5(o.h5, s, &w, &alpha, prov);
  }
  if (file) {
    file->commit();
  } else if (!(std::cout << std::flush)) {
    throw OutputError("stdout", "", "write failed");
  }
}

}  // namespace

void addWindCommand(CLI::App& app, int argc, char** argv) {
  auto o = std::make_shared<WindOptions>();
  CLI::App* w = app.add_subcommand("wind", "Wind profile and the wind angle alpha_w(t) (CSV, optionally HDF5)");
  w->add_option("--profile", o->profile, "Synthetic data file (.toml) or measured profile (.csv)");
  w->add_option("--kind", o->kind, "synthetic | reversed_shear | measured | none (default: by file extension)")
      ->check(CLI::IsMember({"synthetic", "reversed_shear", "measured", "none"}));
  w->add_option("--envelope", o->envelope, "Envelope table of the data file (annual, may_december)")->capture_default_str();
  w->add_option("--trigger", o->trigger, "Reference altitude: mach1 | max_qalpha | max_q | max_qdot | mach2")->capture_default_str()
      ->check(CLI::IsMember({"mach1", "max_qalpha", "max_q", "max_qdot", "mach2"}));
  w->add_option("--h-ref-km", o->h_ref_km, "Reference altitude (km); overrides --trigger")->check(kFinite);
  w->add_option("--plane", o->plane, "pitch | yaw")->capture_default_str()->check(CLI::IsMember({"pitch", "yaw"}));
  w->add_option("--azimuth", o->azimuth, "Flight azimuth (deg from north; measured profiles)")->check(kFinite);
  w->add_option("--sign", o->sign, "+1 or -1: sense of the in-plane wind")->capture_default_str()->check(CLI::IsMember({1, -1}));
  w->add_option("--trajectory", o->trajectory, "Reference trajectory CSV: t[s],altitude,V,Mach,q,chi_c")
      ->check(CLI::ExistingFile);
  w->add_option("--interp", o->interp, "Trajectory interpolation: linear | cubic")->capture_default_str()
      ->check(CLI::IsMember({"linear", "cubic"}));
  w->add_option("--what", o->what, "profile | alpha (default: alpha with a trajectory, else profile)")
      ->check(CLI::IsMember({"profile", "alpha"}));
  w->add_option("--dt", o->dt, "alpha_w sample step (s); default: the trajectory's times")->check(kPositive);
  w->add_option("-o,--out", o->out, "Output CSV (default: stdout)");
  w->add_option("--vehicle", o->vehicle, "Reference trajectory from a vehicle description (TOML) instead of --trajectory");
  w->add_option("--h5", o->h5, "Also write the profile (and alpha_w) as HDF5");
  w->callback([o, argc, argv]() {
    try {
      std::vector<std::string> inputs;
      for (const std::string& f : {o->profile, o->vehicle, o->trajectory})
        if (!f.empty()) inputs.push_back(f);
      if (!o->vehicle.empty())
        for (const std::string& f : vehicleTableFiles(o->vehicle)) inputs.push_back(f);
      runWind(*o, makeProvenance(argc, argv, inputs));
    } catch (const std::exception& e) {
      std::cerr << "lvsim wind: " << e.what() << '\n';
      throw CLI::RuntimeError(exitCodeOf(e));
    }
  });
}

}  // namespace lvsim
