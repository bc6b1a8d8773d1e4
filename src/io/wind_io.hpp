#pragma once
// Wind input files: the synthetic / reversed-shear data file (TOML, configs/wind/), measured profiles and
// reference trajectories (CSV with units in the header), the [wind] table of a case file, and CSV output.
// Formats: docs/wind.md. All errors are InputError ("file:line: key: what").
#include <iosfwd>
#include <map>
#include <string>
#include <toml++/toml.h>
#include <vector>

#include "lvsim/model/provenance.hpp"
#include "lvsim/model/wind.hpp"
#include "lvsim/sim/case_fields.hpp"

namespace lvsim {

// Contents of a synthetic wind data file.
struct SyntheticWindData {
  std::string file, title;
  bool placeholder = true;  // the file's own flag: true = the numbers are not criteria data
  std::string placeholder_note;
  std::map<std::string, Table1D> envelopes;  // [envelope.NAME], e.g. "annual", "may_december"
  ShearTable buildup, backoff;
  Gust gust;
  double sample_step = 25.0;                    // m, [sampling] sample_step_m (numerical, optional)
  std::map<std::string, Provenance> provenance;  // "envelope.annual", "shear.buildup", "gust", ...

  // The construction inputs with one named envelope; throws InputError for an unknown name.
  SyntheticSpec spec(const std::string& envelope) const;
};

SyntheticWindData readSyntheticWindFile(const std::string& path);

// Measured profile CSV: '#' comment lines; a header naming the columns altitude, speed, direction with
// units in brackets (altitude [m|km|ft], speed [m/s|kt|ft/s], direction [deg], FROM, 0..360), e.g.
// "altitude[km],speed[kt],direction[deg]"; one row per altitude, strictly increasing.
WindProfile readMeasuredWindCsv(const std::string& path);

// Reference trajectory CSV: columns t[s], altitude[m|km|ft], V[m/s|ft/s|kt], Mach[-] (or no unit),
// q[Pa|kPa|lbf/ft2], chi_c[deg|rad]; t strictly increasing.
ReferenceTrajectory readTrajectoryCsv(const std::string& path, Interp interp = Interp::Linear);

// One wind case (the [wind] table of a case file, or the `lvsim wind` options): the data file's
// name and the placement (model/wind.hpp).
struct WindCase : WindPlacement {
  std::string kind = "none";  // a name of windKindNames()
  std::string profile_file;  // TOML data file (synthetic, reversed_shear) or CSV (measured)
  std::string envelope = "annual";
};

// The kind's names as the text WindCase holds (from the model's one table, windKindNames()).
const Names<std::string>& windKindTexts();

// The [wind] field list (sim/case_fields.hpp): reader, /config and docs table. The reader checks
// that a measured profile has its azimuth and, with the case, that the profile file exists.
template <class V, class Wind>  // Wind: WindCase, const or not
void visitWindFields(V& v, Wind& w) {
  v.choice({"kind", "1", "the profile (none: calm)", true}, w.kind, windKindTexts(), kWindKindNoun);
  v.path({"profile", "1", "data file: TOML (synthetic, reversed_shear; docs/wind.md) or CSV (measured); must exist",
          false, "none (required unless kind = none)"},
         w.profile_file);
  v.text({"envelope", "1", "envelope of the synthetic data file ([envelope.NAME])"}, w.envelope);
  v.choice({"trigger", "1", "flight event that places the synthetic profile's reference altitude"}, w.trigger,
           windTriggerNames(), kWindTriggerNoun);
  v.scaled({"h_ref_km", "km", "reference altitude; given: overrides the trigger"}, w.h_ref, 1000.0, Range::any);
  v.choice({"plane", "1", "the plane of the wind component"}, w.plane, windPlaneNames(), kWindPlaneNoun);
  v.number({"azimuth_deg", "deg", "flight azimuth (required for a measured profile)"}, w.azimuth_deg, Range::any);
  v.number({"sign", "1", "sign of the in-plane component (+1: tailwind in pitch, toward the right in yaw)"}, w.sign,
           Range::sign);
}

// Reads the [wind] table by visitWindFields (profile resolved against the case file's directory, not
// checked here). Unknown keys are errors.
WindCase parseWindCase(const toml::table& wind, const std::string& case_file);

// The case with its data file read (the profile CSV, or the synthetic data file with its envelope),
// for the model's buildWindSetup. Errors: InputError naming the data file.
WindSpec readWindSpec(const WindCase& c);

// CSV output ('#' comment lines first). Profile: altitude[m],speed[m/s][,direction[deg]] at its knots.
void writeWindProfileCsv(std::ostream& os, const WindProfile& p, const std::vector<std::string>& comments);
// alpha_w at the table's knots: t[s],altitude[m],V[m/s],chi_c[deg],V_w[m/s],alpha_w[rad],alpha_w[deg].
void writeAlphaWCsv(std::ostream& os, const WindExcitation& w, const Table1D& alpha_w,
                    const std::vector<std::string>& comments);

}  // namespace lvsim
