#include "lvsim/io/data_output.hpp"

#include <cstdio>
#include <functional>

#include "lvsim/io/h5file.hpp"
#include "lvsim/io/output_file.hpp"

namespace lvsim {

namespace {

std::vector<double> nodeTimes(const DataProgramResult& r) {
  std::vector<double> t;
  for (const Section2& c : r.coefficients) t.push_back(c.t);
  return t;
}

// One column per Section 2 field over the nodes, in visitSection2 order.
struct Column {
  std::string name, units, long_name;
  std::vector<double> values;
};

std::vector<Column> section2Columns(const DataProgramResult& r) {
  std::vector<Column> cols;
  Section2 probe;
  visitSection2([&](const FieldInfo& f, double&) { cols.push_back({fieldName(f.name, f.i, f.k), f.units, f.long_name, {}}); }, probe);
  for (Section2 c : r.coefficients) {
    std::size_t n = 0;
    visitSection2([&](const FieldInfo&, double& v) { cols[n++].values.push_back(v); }, c);
  }
  return cols;
}

std::vector<Column> cascadeColumns(const std::vector<CascadeCoefficients>& set) {
  std::vector<Column> cols;
  visitCascadeColumns([&](const std::string& name, const char* units, const std::string& long_name, auto get) {
    Column c{name, units, long_name, {}};
    c.values.reserve(set.size());
    for (const CascadeCoefficients& k : set) c.values.push_back(get(k));
    cols.push_back(std::move(c));
  });
  return cols;
}

std::vector<Column> physicalColumns(const DataProgramResult& r) {
  using Get = std::function<double(const PhysicalPoint&)>;
  struct Spec { std::string name; const char* units; const char* long_name; Get get; };
  std::vector<Spec> specs = {
      {"F", "N", "total thrust", [](const PhysicalPoint& p) { return p.F; }},
      {"F_c", "N", "control-engine thrust", [](const PhysicalPoint& p) { return p.F_c; }},
      {"D", "N", "axial drag", [](const PhysicalPoint& p) { return p.D; }},
      {"m", "kg", "vehicle mass", [](const PhysicalPoint& p) { return p.m; }},
      {"I", "kg m^2", "pitch inertia about the CG", [](const PhysicalPoint& p) { return p.I; }},
      {"x_cg", "m", "CG station", [](const PhysicalPoint& p) { return p.x_cg; }},
      {"q", "Pa", "dynamic pressure", [](const PhysicalPoint& p) { return p.q; }},
      {"V", "m/s", "speed relative to the air", [](const PhysicalPoint& p) { return p.V; }},
      {"mach", "1", "Mach number", [](const PhysicalPoint& p) { return p.mach; }},
      {"altitude", "m", "altitude", [](const PhysicalPoint& p) { return p.altitude; }},
      {"chi_c", "rad", "commanded pitch attitude from vertical", [](const PhysicalPoint& p) { return p.chi_c; }},
      {"C_Nalpha", "1/rad", "normal-force gradient", [](const PhysicalPoint& p) { return p.C_Nalpha; }},
      {"x_cp", "m", "centre-of-pressure station", [](const PhysicalPoint& p) { return p.x_cp; }},
  };
  for (int i = 0; i < 3; ++i) {
    static const char* mode_names[3][3] = {{"f_b_1", "omega_b_1", "T_1"}, {"f_b_2", "omega_b_2", "T_2"}, {"f_b_3", "omega_b_3", "T_3"}};
    static const char* slosh_names[3][4] = {{"m_s_1", "x_s_1", "f_s_1", "omega_s_1"}, {"m_s_2", "x_s_2", "f_s_2", "omega_s_2"},
                                            {"m_s_3", "x_s_3", "f_s_3", "omega_s_3"}};
    specs.push_back({mode_names[i][0], "Hz", "bending mode frequency", [i](const PhysicalPoint& p) { return p.omega_b(i) / (2 * M_PI); }});
    specs.push_back({mode_names[i][1], "rad/s", "bending mode frequency", [i](const PhysicalPoint& p) { return p.omega_b(i); }});
    specs.push_back({mode_names[i][2], "kg", "bending generalized mass", [i](const PhysicalPoint& p) { return p.T(i); }});
    specs.push_back({slosh_names[i][0], "kg", "slosh mass", [i](const PhysicalPoint& p) { return p.m_s(i); }});
    specs.push_back({slosh_names[i][1], "m", "slosh mass station", [i](const PhysicalPoint& p) { return p.x_s(i); }});
    specs.push_back({slosh_names[i][2], "Hz", "slosh frequency", [i](const PhysicalPoint& p) { return p.omega_s(i) / (2 * M_PI); }});
    specs.push_back({slosh_names[i][3], "rad/s", "slosh frequency", [i](const PhysicalPoint& p) { return p.omega_s(i); }});
  }
  // Aero integrals of dC_Nalpha/dx against the mode shapes (Section 2 definitions; i mode, k mode).
  for (int i = 0; i < 3; ++i) {
    const std::string n = std::to_string(i + 1);
    specs.push_back({"C_Nbl_" + n, "1/(rad m)", "aero integral C_Nbl,i: int dC_Nalpha/dx Y_i' dx", [i](const PhysicalPoint& p) { return p.C_Nbl(i); }});
    specs.push_back({"C_mbl_" + n, "1/rad", "aero integral C_mbl,i: int dC_Nalpha/dx (x - x_cg) Y_i' dx", [i](const PhysicalPoint& p) { return p.C_mbl(i); }});
    specs.push_back({"C_Abl_" + n, "1/rad", "aero integral C_Abl,i: int dC_Nalpha/dx Y_i dx", [i](const PhysicalPoint& p) { return p.C_Abl(i); }});
    for (int k = 0; k < 3; ++k) {
      const std::string ik = n + std::to_string(k + 1);
      specs.push_back({"C_bl_" + ik, "1/(rad m)", "aero integral C_bl,ik: int dC_Nalpha/dx Y_i Y_k' dx", [i, k](const PhysicalPoint& p) { return p.C_bl(i, k); }});
      specs.push_back({"C_dbl_" + ik, "1/rad", "aero integral C_dbl,ik: int dC_Nalpha/dx Y_i Y_k dx", [i, k](const PhysicalPoint& p) { return p.C_dbl(i, k); }});
    }
  }
  std::vector<Column> cols;
  for (const Spec& s : specs) {
    Column c{s.name, s.units, s.long_name, {}};
    for (const PhysicalPoint& p : r.points) c.values.push_back(s.get(p));
    cols.push_back(std::move(c));
  }
  return cols;
}

std::vector<Column> diagnosticColumns(const DataProgramResult& r) {
  std::vector<Column> cols = {{"asymmetry", "1", "max|S - S^T|/max|S| of S = D*M", {}},
                              {"cholesky_ok", "1", "1 if D*M is positive definite", {}},
                              {"det_M", "1", "determinant of M (mixed units)", {}},
                              {"cond_M", "1", "2-norm condition number of M", {}},
                              {"cond_A_se_free", "1", "condition of the slosh pivot, free gimbal", {}},
                              {"cond_A_se_locked", "1", "condition of the slosh pivot, gimbal held", {}}};
  for (const NodeDiagnostics& d : r.diagnostics) {
    cols[0].values.push_back(d.asymmetry);
    cols[1].values.push_back(d.cholesky_ok ? 1.0 : 0.0);
    cols[2].values.push_back(d.det_M);
    cols[3].values.push_back(d.cond_M);
    cols[4].values.push_back(d.cond_A_se_free);
    cols[5].values.push_back(d.cond_A_se_locked);
  }
  return cols;
}

// Mode shapes Y_i, Y_i' on the first node's station grid (the FE beam nodes), every node evaluated
// there by its own cubic Hermite interpolant (exact for FE modes, which are cubic per element).
void writeModes(H5Writer& w, const std::vector<double>& t, const std::vector<ModeShapeSet>& modes) {
  if (modes.empty() || modes.front().x.empty()) return;
  const std::vector<double>& x = modes.front().x;
  w.writeScale("modes", "time", t, "s", "flight time");
  w.writeScale("modes", "x", x, "m", "station (the bending model's grid at the first node)");
  for (int i = 0; i < 3; ++i) {
    std::vector<double> Y, Yp;
    for (const ModeShapeSet& m : modes)
      for (double s : x) Y.push_back(m.value(i, s)), Yp.push_back(m.slope(i, s));
    const std::string n = std::to_string(i + 1);
    w.write2D("modes", "Y_" + n, {"time", "x"}, Y, "1", "bending mode " + n + " shape (nose-normalised)");
    w.write2D("modes", "Yp_" + n, {"time", "x"}, Yp, "1/m", "bending mode " + n + " slope dY/dx");
  }
}

void writeGroup(H5Writer& w, const std::string& group, const std::vector<double>& t, const std::vector<Column>& cols) {
  w.writeScale(group, "time", t, "s", "flight time");
  for (const Column& c : cols) w.writeSeries(group, c.name, "time", c.values, c.units, c.long_name);
}

std::string joinLines(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : "\n") + x;
  return s;
}

void listingBlock(std::ostream& out, const std::string& title, const std::vector<double>& t, const std::vector<Column>& cols) {
  constexpr std::size_t kPerBlock = 6;
  out << "\n" << title << "\n";
  for (std::size_t c0 = 0; c0 < cols.size(); c0 += kPerBlock) {
    char buf[64];
    out << "\n     TIME (s)";
    for (std::size_t c = c0; c < std::min(cols.size(), c0 + kPerBlock); ++c) {
      std::snprintf(buf, sizeof buf, " %15s", cols[c].name.c_str());
      out << buf;
    }
    out << "\n             ";
    for (std::size_t c = c0; c < std::min(cols.size(), c0 + kPerBlock); ++c) {
      std::snprintf(buf, sizeof buf, " %15s", ("[" + cols[c].units + "]").c_str());
      out << buf;
    }
    out << "\n";
    for (std::size_t n = 0; n < t.size(); ++n) {
      std::snprintf(buf, sizeof buf, "%13.4f", t[n]);
      out << buf;
      for (std::size_t c = c0; c < std::min(cols.size(), c0 + kPerBlock); ++c) {
        std::snprintf(buf, sizeof buf, " %15.7E", cols[c].values[n]);
        out << buf;
      }
      out << "\n";
    }
  }
}

}  // namespace

std::string fieldName(const char* name, int i, int k) {
  std::string s = name;
  if (i > 0) s += "_" + std::to_string(i);
  if (k > 0) s += std::to_string(k);
  return s;
}

void writeDataProgramH5(const std::string& path, const DataProgramResult& r, const ProvenanceAttrs& prov,
                        const std::string& content_hash) {
  H5Writer w(path);
  writeProvenance(w, prov);
  w.setIntAttr("/", "coefficient_schema_version", kCoefficientSchemaVersion);
  w.setStringAttr("/", "content_hash", content_hash);
  w.setStringAttr("/", "variant", r.variant == Variant::Resolved ? "resolved" : "1967-literal");
  w.setStringAttr("/", "placeholders", joinLines(r.placeholders));
  w.setIntAttr("/", "n_placeholders", static_cast<std::int64_t>(r.placeholders.size()));
  const std::vector<double> t = nodeTimes(r);
  writeGroup(w, "section2", t, section2Columns(r));
  writeGroup(w, "cascade_free", t, cascadeColumns(r.cascade_free));
  writeGroup(w, "cascade_locked", t, cascadeColumns(r.cascade_locked));
  writeGroup(w, "physical", t, physicalColumns(r));
  writeGroup(w, "diagnostics", t, diagnosticColumns(r));
  writeModes(w, t, r.modes);
  w.commit();
}

void writeDataProgramListing(const std::string& path, const DataProgramResult& r, const ProvenanceAttrs& prov) {
  AtomicTextFile file(path);
  std::ostream& out = file.stream();
  out << "LAUNCH VEHICLE DATA PROGRAM (lvsim) -- COEFFICIENTS VERSUS FLIGHT TIME\n";
  for (const auto& [k, v] : prov)
    if (k.rfind("input_text", 0) != 0) out << "  " << k << ": " << v << "\n";
  out << "  variant: " << (r.variant == Variant::Resolved ? "resolved" : "1967-literal") << "\n";
  out << "  placeholder inputs (grade E or R): " << r.placeholders.size() << "\n";
  for (const auto& p : r.placeholders) out << "    " << p << "\n";
  const std::vector<double> t = nodeTimes(r);
  listingBlock(out, "PHYSICAL INPUTS", t, physicalColumns(r));
  listingBlock(out, "SECTION 2 COEFFICIENTS", t, section2Columns(r));
  listingBlock(out, "CASCADE COEFFICIENTS, GIMBAL FREE", t, cascadeColumns(r.cascade_free));
  listingBlock(out, "CASCADE COEFFICIENTS, GIMBAL HELD ON ITS STOP", t, cascadeColumns(r.cascade_locked));
  listingBlock(out, "MASS-MATRIX CHECKS", t, diagnosticColumns(r));
  file.commit();
}

}  // namespace lvsim
