#include "cli/cmd_wind.hpp"

#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "io/wind_io.hpp"

namespace lvsim {

namespace {

struct WindOptions {
  std::string profile, kind, envelope = "annual", trigger = "max_qalpha", plane = "pitch";
  std::string trajectory, interp = "linear", what, out;
  double h_ref_km = std::nan(""), azimuth = std::nan(""), dt = 0.0;
  int sign = 1;
};

std::vector<double> sampleTimes(const ReferenceTrajectory& tr, double dt) {
  if (dt <= 0) return tr.altitude.x();
  std::vector<double> t;
  const double n = std::floor((tr.tEnd() - tr.tBegin()) / dt + 1e-9);
  for (int i = 0; i <= static_cast<int>(n); ++i) t.push_back(tr.tBegin() + i * dt);
  if (tr.tEnd() - t.back() > 1e-9) t.push_back(tr.tEnd());
  return t;
}

void runWind(const WindOptions& o) {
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
  if (!o.trajectory.empty())
    traj = readTrajectoryCsv(o.trajectory, o.interp == "cubic" ? Interp::Cubic : Interp::Linear);
  const WindSetup s = buildWindSetup(c, traj ? &*traj : nullptr);
  if (s.placeholder)
    std::cerr << "lvsim wind: WARNING: " << c.profile_file << " is flagged placeholder (not criteria data)\n";

  const std::string what = !o.what.empty() ? o.what : traj ? "alpha" : "profile";
  std::vector<std::string> comments{"lvsim wind: " + s.description};
  std::ofstream file;
  if (!o.out.empty()) {
    file.open(o.out);
    if (!file) throw std::runtime_error(o.out + ": cannot open for writing");
  }
  std::ostream& os = o.out.empty() ? std::cout : file;
  if (what == "profile") {
    writeWindProfileCsv(os, s.profile, comments);
  } else {
    if (!traj) throw std::invalid_argument("--what alpha needs --trajectory");
    const WindExcitation w = makeWindExcitation(c, s, *traj);
    comments.push_back("plane " + toString(c.plane) + ", sign " + std::to_string(o.sign) +
                       "; alpha_w = atan2(V_w cos chi_c, V - V_w sin chi_c) (pitch), atan2(V_w, V) (yaw)");
    writeAlphaWCsv(os, w, w.alphaWTable(sampleTimes(*traj, o.dt)), comments);
  }
  if (!os) throw std::runtime_error("write failed");
}

}  // namespace

void addWindCommand(CLI::App& app) {
  auto o = std::make_shared<WindOptions>();
  CLI::App* w = app.add_subcommand("wind", "Wind profile and the wind angle alpha_w(t) (CSV output)");
  w->add_option("--profile", o->profile, "Synthetic data file (.toml) or measured profile (.csv)");
  w->add_option("--kind", o->kind, "synthetic | reversed_shear | measured | none (default: by file extension)")
      ->check(CLI::IsMember({"synthetic", "reversed_shear", "measured", "none"}));
  w->add_option("--envelope", o->envelope, "Envelope table of the data file (annual, may_december)")->capture_default_str();
  w->add_option("--trigger", o->trigger, "Reference altitude: mach1 | max_qalpha | max_q | max_qdot | mach2")->capture_default_str()
      ->check(CLI::IsMember({"mach1", "max_qalpha", "max_q", "max_qdot", "mach2"}));
  w->add_option("--h-ref-km", o->h_ref_km, "Reference altitude (km); overrides --trigger");
  w->add_option("--plane", o->plane, "pitch | yaw")->capture_default_str()->check(CLI::IsMember({"pitch", "yaw"}));
  w->add_option("--azimuth", o->azimuth, "Flight azimuth (deg from north; measured profiles)");
  w->add_option("--sign", o->sign, "+1 or -1: sense of the in-plane wind")->capture_default_str()->check(CLI::IsMember({1, -1}));
  w->add_option("--trajectory", o->trajectory, "Reference trajectory CSV: t[s],altitude,V,Mach,q,chi_c")
      ->check(CLI::ExistingFile);
  w->add_option("--interp", o->interp, "Trajectory interpolation: linear | cubic")->capture_default_str()
      ->check(CLI::IsMember({"linear", "cubic"}));
  w->add_option("--what", o->what, "profile | alpha (default: alpha with a trajectory, else profile)")
      ->check(CLI::IsMember({"profile", "alpha"}));
  w->add_option("--dt", o->dt, "alpha_w sample step (s); default: the trajectory's times");
  w->add_option("-o,--out", o->out, "Output CSV (default: stdout)");
  w->callback([o]() {
    try {
      runWind(*o);
    } catch (const std::exception& e) {
      std::cerr << "lvsim wind: error: " << e.what() << '\n';
      throw CLI::RuntimeError(1);
    }
  });
}

}  // namespace lvsim
