#pragma once
// Wind: the seed's only external excitation, the wind angle alpha_w(t) (B.4, Section B.5).
// Profiles of horizontal wind speed (and, for measured data, direction) versus altitude; the MSFC-style
// synthetic and reversed-shear construction (saturn-v-as506-data.md §7.1); alpha_w along a reference
// trajectory in the pitch or yaw plane (equations-notes E18, default 6). Physics only: no file formats.
// Conventions and formulas: docs/wind.md.
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "lvsim/model/table.hpp"

namespace lvsim {

// Horizontal wind versus geometric altitude h (m).
struct WindProfile {
  Table1D speed;                 // V_w(h) >= 0, m/s
  Table1D direction_from;        // meteorological direction FROM, deg clockwise from north, unwrapped
                                 // (continuous across 0/360); empty for scalar (synthetic) profiles
  std::vector<double> h_breaks;  // altitudes (m) of slope discontinuities, sorted ascending
  std::string label;

  bool hasDirection() const { return !direction_from.empty(); }
  double speedAt(double h) const { return speed(h); }
  double directionFromAt(double h) const;  // in [0, 360); throws std::logic_error for scalar profiles
};

// Measured profile from knots. Directions (deg FROM, any finite value) are unwrapped so that each step
// between knots is the shorter way round (|step| <= 180 deg): 359 -> 1 interpolates through 0, not 180.
// Every knot is a break. Throws std::invalid_argument on bad knots (Table1D rules, negative speed).
WindProfile measuredProfile(std::vector<double> h, std::vector<double> speed,
                            std::vector<double> direction_from_deg, std::string label = "measured");

// Zero wind everywhere.
WindProfile calmProfile();

// Horizontal wind (speed, direction FROM) resolved on the flight azimuth psi (deg from north):
// downrange > 0 blows along psi (a tailwind); crossrange > 0 blows toward psi + 90 deg (right of track).
struct WindComponents {
  double downrange, crossrange;  // m/s
};
WindComponents projectWind(double speed, double direction_from_deg, double azimuth_deg);

// ---- MSFC-style synthetic profile (all numbers are the caller's; see configs/wind/) -----------------

enum class GustShape { QuasiSquare, OneMinusCos };

// Discrete gust centred on h_ref, peak 'amplitude' at h_ref, zero outside |h - h_ref| > thickness/2.
// QuasiSquare: flat top with linear ramps of length 'ramp' at both edges (0 < ramp <= thickness/2).
// OneMinusCos: amplitude/2 (1 - cos(2 pi (h - h_ref + thickness/2) / thickness)); 'ramp' unused.
struct Gust {
  double amplitude = 0.0;  // m/s
  double thickness = 0.0;  // m, total base width
  GustShape shape = GustShape::QuasiSquare;
  double ramp = 0.0;       // m
};
double gustSpeed(const Gust& g, double dh);  // gust increment at h - h_ref = dh

// Speed change Delta W over a layer of thickness dh >= 0 (m): the table (first knot at exactly 1000 m,
// held beyond its last knot) for dh >= 1 km; DeltaW(1 km) (dh / 1 km)^exponent below (Fichtl 1972).
struct ShearTable {
  Table1D dW;               // Delta W (m/s) versus Delta h (m)
  double exponent = 0.7;    // thin-layer law exponent
};
double shearSpeedChange(const ShearTable& s, double dh);

struct SyntheticSpec {
  Table1D envelope;     // scalar wind-speed envelope W_env(h) (95th percentile), m/s versus m
  ShearTable buildup;   // shear build-up below h_ref (speed rises toward h_ref)
  ShearTable backoff;   // back-off above h_ref (speed falls above h_ref)
  Gust gust;
  double sample_step = 25.0;  // m: knot spacing of the tabulated profile away from h_ref
};
void validate(const SyntheticSpec& s);  // throws std::invalid_argument naming the offending part

// Synthetic profile with reference altitude h_ref (m, inside the envelope's range):
//   W(h) = clamp(W_env(h_ref) - DeltaW_side(|h - h_ref|), 0, W_env(h)) + gust(h - h_ref),
// side = buildup below h_ref, backoff above. So W(h_ref) = W_env(h_ref) + gust amplitude.
WindProfile syntheticProfile(const SyntheticSpec& s, double h_ref);

// Reversed shear: the same envelope-touching construction with the shear reversed in sense, i.e. the
// build-up table applied ABOVE h_ref (speed falls with altitude through h_ref at the 99 % shear) and the
// back-off table below; no gust. [R] construction, see docs/wind.md.
WindProfile reversedShearProfile(const SyntheticSpec& s, double h_ref);

// ---- Reference trajectory and the trigger conditions --------------------------------------------------

// Reference trajectory versus flight time t (s), supplied by the caller (LVDP output).
struct ReferenceTrajectory {
  Table1D altitude;  // h (m)
  Table1D V;         // Earth-relative speed (m/s)
  Table1D Mach;      // -
  Table1D q;         // dynamic pressure (Pa)
  Table1D chi_c;     // flight-path direction from the vertical (rad)

  // All columns on one time grid; throws std::invalid_argument on bad data.
  static ReferenceTrajectory fromColumns(const std::vector<double>& t, const std::vector<double>& h,
                                         const std::vector<double>& V, const std::vector<double>& Mach,
                                         const std::vector<double>& q, const std::vector<double>& chi_c,
                                         Interp interp = Interp::Linear);
  double tBegin() const { return altitude.x().front(); }
  double tEnd() const { return altitude.x().back(); }
};

enum class WindPlane { Pitch, Yaw };

// Where the synthetic profile touches the envelope (docs/wind.md "Triggers"):
//   Mach1, Mach2: first time Mach reaches 1 (2);
//   MaxQ: time of max q;
//   MaxQdot: time of max dq/dt;
//   MaxQAlpha: time of max q |alpha_w| with alpha_w from the envelope speed plus the gust amplitude at
//     the vehicle's altitude, i.e. the qα the synthetic profile produces at its own h_ref.
enum class WindTrigger { Mach1, MaxQAlpha, MaxQ, MaxQdot, Mach2 };
// sign: the in-plane sense of the wind for MaxQAlpha (as WindExcitation's sign); unused otherwise.
// Throws std::invalid_argument if the trajectory never reaches the Mach number.
double triggerTime(const ReferenceTrajectory& tr, WindTrigger trig, const SyntheticSpec& s,
                   WindPlane plane, double sign = 1.0);

// Extremum / crossing helpers on a Table1D (exact for Linear; for Cubic they use the spline's
// piecewise-quadratic slope and piecewise-linear second derivative).
double firstCrossing(const Table1D& f, double level);  // first x with f(x) = level (knot scan, bisection)
double argMax(const Table1D& f);                       // x of the largest value
double argMaxSlope(const Table1D& f);                  // x of the largest slope (Linear: steepest
                                                       // segment's midpoint, first one if tied)

// ---- alpha_w ------------------------------------------------------------------------------------------

// Seed B.4: alpha_w = atan(V_w cos chi_c / (V - V_w sin chi_c)), V_w > 0 downrange (tailwind), chi_c
// from the vertical. Evaluated as atan2, which equals the printed atan whenever V > V_w sin chi_c and
// stays finite at V = 0 (V_w = 0 gives 0; V_w != 0 gives the geometric angle of the relative wind).
double alphaWPitch(double V_w, double V, double chi_c);
// Yaw plane: alpha_w = atan2(V_w, V) with V_w the crossrange component (fully normal to the path).
double alphaWYaw(double V_w, double V);

// alpha_w(t) for one wind case on one reference trajectory.
class WindExcitation {
 public:
  // azimuth_deg: flight azimuth psi, required (finite) for profiles with direction; ignored otherwise.
  // sign: +1 or -1; multiplies the in-plane component (for a scalar profile the whole speed is the
  // in-plane component: +1 = tailwind in the pitch plane, toward the right in the yaw plane).
  WindExcitation(WindProfile profile, ReferenceTrajectory traj, WindPlane plane,
                 double azimuth_deg = std::numeric_limits<double>::quiet_NaN(), double sign = 1.0);

  double windComponent(double h) const;  // V_w in the chosen plane at altitude h, m/s
  double alphaW(double t) const;         // rad
  // Table of alpha_w on the union of 'times' (strictly increasing) and the breakpoints inside them.
  Table1D alphaWTable(const std::vector<double>& times) const;
  // Times (within the trajectory) when the vehicle crosses the profile's break altitudes, ascending.
  std::vector<double> breakpoints() const;

  const WindProfile& profile() const { return profile_; }
  const ReferenceTrajectory& trajectory() const { return traj_; }
  WindPlane plane() const { return plane_; }

 private:
  WindProfile profile_;
  ReferenceTrajectory traj_;
  WindPlane plane_;
  double azimuth_deg_, sign_;
};

// ---- A wind case: its profile built from its data ----------------------------------------------------

enum class WindKind { None, Synthetic, ReversedShear, Measured };

// Names as case files and `lvsim wind` spell them (one table each for parsing, printing and the
// case's field list, io/wind_io.hpp); the parsers throw std::invalid_argument "unknown NOUN 'x'
// (names)", NOUN being the kWind*Noun below.
template <class E>
using WindNames = std::vector<std::pair<const char*, E>>;
const WindNames<WindKind>& windKindNames();
const WindNames<WindTrigger>& windTriggerNames();
const WindNames<WindPlane>& windPlaneNames();
inline constexpr const char* kWindKindNoun = "kind";
inline constexpr const char* kWindTriggerNoun = "wind trigger";
inline constexpr const char* kWindPlaneNoun = "wind plane";
WindKind parseWindKind(const std::string& s);        // none, synthetic, reversed_shear, measured
WindTrigger parseWindTrigger(const std::string& s);  // mach1, max_qalpha, max_q, max_qdot, mach2
WindPlane parseWindPlane(const std::string& s);      // pitch, yaw
std::string toString(WindKind k);
std::string toString(WindTrigger t);
std::string toString(WindPlane p);

// How a case places and projects its profile: every [wind] choice but the data itself.
struct WindPlacement {
  WindTrigger trigger = WindTrigger::MaxQAlpha;
  double h_ref = std::numeric_limits<double>::quiet_NaN();  // m; finite: overrides the trigger
  WindPlane plane = WindPlane::Pitch;
  double azimuth_deg = std::numeric_limits<double>::quiet_NaN();  // flight azimuth, measured profiles
  double sign = 1.0;
};

// A wind case with its data read (io/wind_io.hpp readWindSpec parses the files into it).
struct WindSpec : WindPlacement {
  WindKind kind = WindKind::None;
  std::string source;        // the data file, for the description and messages
  WindProfile measured;      // Measured: the profile as read
  SyntheticSpec synthetic;   // Synthetic, ReversedShear: the data file's construction inputs ...
  std::string envelope;      // ... with this envelope
  bool placeholder = false;  // the data file's flag: its numbers are not criteria data
};

// The profile of a case. traj may be null when no trigger is needed (kind none/measured, or h_ref given).
struct WindSetup {
  WindProfile profile;
  double t_ref = std::numeric_limits<double>::quiet_NaN();  // trigger time (s), synthetic kinds
  double h_ref = std::numeric_limits<double>::quiet_NaN();  // reference altitude (m)
  bool placeholder = false;                                 // the data file's placeholder flag
  std::string description;                                  // one line for listings and CSV headers
};
// Throws std::invalid_argument (a trigger without a trajectory; the construction's checks, prefixed
// with the data file's name).
WindSetup buildWindSetup(const WindSpec& s, const ReferenceTrajectory* traj);
WindExcitation makeWindExcitation(const WindSpec& spec, const WindSetup& s, const ReferenceTrajectory& traj);

}  // namespace lvsim
