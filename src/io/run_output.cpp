#include "lvsim/io/run_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "lvsim/io/h5file.hpp"
#include "lvsim/model/closed_loop.hpp"  // stiffnessRatio

namespace lvsim {

namespace {

// Event kinds and their int32 codes (the position in this list) in /events/kind.
const std::vector<std::string>& eventKinds() {
  static const std::vector<std::string> kinds = {"stick_pos", "stick_neg", "graze", "release", "aero_switch",
                                                 "breakpoint"};
  return kinds;
}

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

// long_name of a trajectory variable of the closed-loop vehicle (docs/symbols.md); other names
// describe themselves.
std::string longName(const std::string& name) {
  static const std::map<std::string, std::string> known = {
      {"beta", "engine gimbal angle"},
      {"Y", "lateral drift"},
      {"phi", "pitch attitude"},
      {"eta_1", "bending mode 1 generalized displacement"},
      {"eta_2", "bending mode 2 generalized displacement"},
      {"eta_3", "bending mode 3 generalized displacement"},
      {"Ys_1", "slosh mass 1 displacement"},
      {"Ys_2", "slosh mass 2 displacement"},
      {"Ys_3", "slosh mass 3 displacement"},
      {"z_I", "a2/s integrator state"},
      {"alpha", "angle of attack"},
      {"alpha_w", "wind angle of attack"},
      {"beta_c", "gimbal command"},
      {"beta_A", "actuator output"},
      {"q_alpha", "dynamic pressure times angle of attack"},
      {"BM_x", "bending moment at the station"},
      {"accel", "accelerometer signal y''(x_a)"},
      {"phi_i", "position gyro signal"},
      {"r_i", "rate gyro signal"},
      {"gimbal_mode", "gimbal stop mode (0 free, 1 on the positive stop, -1 on the negative stop)"},
      {"beta_ddot_free", "free gimbal acceleration beta''_free"},
      {"a0", "applied gain a0 (attitude, B.4)"},
      {"a1", "applied gain a1 (attitude rate, B.4)"},
      {"a2", "applied gain a2 (attitude integral, B.4)"},
      {"K_N", "applied gain K_N (bending filter, B.4)"},
      {"g2", "applied gain g2 (accelerometer, B.4)"},
      {"g3", "applied gain g3 (drift, B.4)"},
      {"g4", "applied gain g4 (drift rate, B.4)"},
  };
  if (auto it = known.find(name); it != known.end()) return it->second;
  const std::string dot = "_dot";
  if (name.size() > dot.size() && name.compare(name.size() - dot.size(), dot.size(), dot) == 0)
    return "rate of " + longName(name.substr(0, name.size() - dot.size()));
  if (const auto p = name.find(".x"); p != std::string::npos)
    return name.substr(0, p) + " filter state " + name.substr(p + 1);
  return name;
}

std::string statUnits(const std::string& key) {
  static const std::set<std::string> seconds = {"dt", "initial_step", "last_step", "t_start", "t_end"};
  const bool suffix = key.size() > 2 && key.compare(key.size() - 2, 2, "_s") == 0;
  return suffix || seconds.count(key) ? "s" : "1";
}

// Series `name` over `time` from column j of the record's per-sample values, as it is stored.
void writeColumn(H5Writer& w, const std::string& g, const std::string& name, const SampleColumns& c, std::size_t j,
                 const std::string& units, const std::string& long_name) {
  const Eigen::Map<const Eigen::VectorXd> v = c.column(j);
  w.writeSeries(g, name, "time", v.data(), static_cast<std::size_t>(v.size()), units, long_name);
}

template <class Int>
std::vector<Int> indices(std::size_t n) {
  std::vector<Int> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<Int>(i);
  return v;
}

template <class Int, class Get>
std::vector<Int> intField(const std::vector<StepInfo>& steps, Get get) {
  std::vector<Int> v;
  for (const auto& s : steps) v.push_back(static_cast<Int>(get(s)));
  return v;
}

void checkRecord(const std::string& path, const RunRecord& r) {
  const RunNames& n = r.names;
  const std::size_t ns = n.state_names.size(), no = n.output_names.size(), m = r.t.size();
  auto bad = [&](const std::string& what) { throw OutputError(path, "", "inconsistent run record: " + what); };
  if (n.state_units.size() != ns || n.output_units.size() != no) bad("names and units differ in number");
  if (r.y.size() != m || r.ydot.size() != m || r.outputs.size() != m || r.mode.size() != m || r.is_event.size() != m)
    bad("per-sample vectors differ in length");
  if (r.y.width() != ns || r.ydot.width() != ns || r.outputs.width() != no)
    bad("samples of the wrong width (states or outputs)");
  for (const auto& e : r.events)
    if (static_cast<std::size_t>(e.y_before.size()) != ns || static_cast<std::size_t>(e.y_after.size()) != ns)
      bad("event at t = " + std::to_string(e.t) + " has y_before/y_after of the wrong size");
  for (const auto& e : r.eigen)
    if (e.lambda.size() != r.eigen.front().lambda.size()) bad("eigenvalue rows differ in length");
}

void checkStatus(const std::string& path, const RunStatusInfo& s) {
  // A built-in name (arkode:TABLE with a known table) or one registered with the sim layer.
  const std::vector<std::string> names = integratorNames();
  const std::string arkode = "arkode:";
  const bool known = s.integrator.rfind(arkode, 0) == 0 ? findArkodeTable(s.integrator.substr(arkode.size())) != nullptr
                                                        : std::find(names.begin(), names.end(), s.integrator) != names.end();
  if (!known) throw OutputError(path, "", "integrator '" + s.integrator + "' is not one of " + join(names, ", "));
  if (!s.ok && s.message.empty()) throw OutputError(path, "", "a failed run needs a status message");
  if (s.message.find('\n') != std::string::npos) throw OutputError(path, "", "status message is not one line");
}

void writeRoot(H5Writer& w, const RunStatusInfo& s, const ProvenanceAttrs& prov) {
  writeProvenance(w, prov);
  w.setStringAttr("/", "integrator", s.integrator);
  w.setStringAttr("/", "status", s.ok ? "ok" : "failed");
  w.setStringAttr("/", "status_message", s.ok ? "" : s.message);
  w.setStringAttr("/", "failure_flag", s.ok ? "" : s.failure_flag);
  w.setDoubleAttr("/", "failure_time", s.ok ? std::numeric_limits<double>::quiet_NaN() : s.failure_time);
  std::vector<std::string> worst;
  for (const auto& [name, value] : s.worst) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", value);
    worst.push_back(name + " " + buf);
  }
  w.setStringAttr("/", "failure_worst", s.ok ? "" : join(worst, "\n"));
  w.setStringAttr("/", "variant", s.variant);
  w.setStringAttr("/", "impact_law", s.impact_law);
  w.setStringAttr("/", "stop_rule", s.stop_rule);
}

void writeTrajectory(H5Writer& w, const RunRecord& r) {
  const std::string g = "trajectory";
  const RunNames& n = r.names;
  w.writeScale(g, "time", r.t, "s", "flight time");
  for (std::size_t j = 0; j < n.output_names.size(); ++j)
    writeColumn(w, g, n.output_names[j], r.outputs, j, n.output_units[j], longName(n.output_names[j]));
  for (std::size_t i = 0; i < n.state_names.size(); ++i) {
    const std::string& s = n.state_names[i];
    if (std::find(n.output_names.begin(), n.output_names.end(), s) == n.output_names.end())
      writeColumn(w, g, s, r.y, i, n.state_units[i], longName(s));
    writeColumn(w, g, "ddt_" + s, r.ydot, i, perSecond(n.state_units[i]),
                  "time derivative of " + longName(s) + " (model right-hand side)");
  }
  std::vector<std::int32_t> mode(r.mode.begin(), r.mode.end());
  w.writeSeries(g, "mode", "time", mode, "1", "model mode (discrete state)");
  const auto gm = std::find(n.output_names.begin(), n.output_names.end(), "gimbal_mode");
  if (gm != n.output_names.end()) {
    std::vector<std::int8_t> flag;
    for (double v : r.outputs.column(static_cast<std::size_t>(gm - n.output_names.begin())))
      flag.push_back(static_cast<std::int8_t>(v));
    w.writeSeries(g, "gimbal_flag", "time", flag, "1", "gimbal stop mode");
    w.setInt8ArrayAttr(g + "/gimbal_flag", "flag_values", {0, 1, -1});
    w.setStringAttr(g + "/gimbal_flag", "flag_meanings", "free stuck_pos stuck_neg");
  }
  w.writeSeries(g, "is_event_sample", "time", r.is_event, "1", "1 for the samples just before and after an event");
}

void writeSteps(H5Writer& w, const std::vector<StepInfo>& st) {
  const std::string g = "steps";
  w.writeScale(g, "step", indices<std::int64_t>(st.size()), "1", "accepted step index");
  std::vector<double> t, h;
  for (const auto& s : st) t.push_back(s.t), h.push_back(s.h);
  w.writeSeries(g, "t", "step", t, "s", "time at the end of the step");
  w.writeSeries(g, "h", "step", h, "s", "step size");
  w.writeSeries(g, "order", "step", intField<std::int32_t>(st, [](const StepInfo& s) { return s.order; }), "1",
                "method order of the step");
  w.writeSeries(g, "mode", "step", intField<std::int32_t>(st, [](const StepInfo& s) { return s.mode; }), "1",
                "model mode");
  w.writeSeries(g, "segment", "step", intField<std::int32_t>(st, [](const StepInfo& s) { return s.segment; }), "1",
                "integration segment index");
  using Counter = long StepInfo::*;
  const std::pair<const char*, Counter> counters[] = {{"steps", &StepInfo::steps},
                                                      {"rhs_evals", &StepInfo::rhs_evals},
                                                      {"rhs_evals_ls", &StepInfo::rhs_evals_ls},
                                                      {"jac_evals", &StepInfo::jac_evals},
                                                      {"err_test_fails", &StepInfo::err_test_fails},
                                                      {"nonlin_conv_fails", &StepInfo::nonlin_conv_fails}};
  for (const auto& [name, member] : counters)
    w.writeSeries(g, name, "step", intField<std::int64_t>(st, [m = member](const StepInfo& s) { return s.*m; }), "1",
                  std::string("cumulative ") + name);
}

void writeEvents(H5Writer& w, const std::string& path, const RunRecord& r) {
  const std::string g = "events";
  const std::vector<EventRecord>& ev = r.events;
  const std::size_t ns = r.names.state_names.size();
  w.writeScale(g, "event", indices<std::int64_t>(ev.size()), "1", "event index");
  w.writeScale(g, "state", indices<std::int64_t>(ns), "1", "state index");
  w.setStringAttr(g + "/state", "names", join(r.names.state_names, " "));
  w.setStringAttr(g + "/state", "units_list", join(r.names.state_units, ", "));
  std::vector<double> t, detail, yb, ya;
  std::vector<std::int32_t> kind, witness, direction, mb, ma;
  const auto& kinds = eventKinds();
  for (const auto& e : ev) {
    const auto k = std::find(kinds.begin(), kinds.end(), e.kind);
    if (k == kinds.end()) throw OutputError(path, "/events", "unknown event kind '" + e.kind + "'");
    t.push_back(e.t), detail.push_back(e.detail);
    kind.push_back(static_cast<std::int32_t>(k - kinds.begin()));
    witness.push_back(e.witness), direction.push_back(e.direction);
    mb.push_back(e.mode_before), ma.push_back(e.mode_after);
    yb.insert(yb.end(), e.y_before.data(), e.y_before.data() + ns);
    ya.insert(ya.end(), e.y_after.data(), e.y_after.data() + ns);
  }
  w.writeSeries(g, "t", "event", t, "s", "event time");
  w.writeSeries(g, "kind", "event", kind, "1", "event kind");
  w.setInt32ArrayAttr(g + "/kind", "flag_values", indices<std::int32_t>(kinds.size()));
  w.setStringAttr(g + "/kind", "flag_meanings", join(kinds, " "));
  w.writeSeries(g, "witness", "event", witness, "1", "index of the witness function that fired (-1: none)");
  w.writeSeries(g, "direction", "event", direction, "1", "direction of the crossing (+1 rising, -1 falling, 0 none)");
  w.writeSeries(g, "mode_before", "event", mb, "1", "model mode before the event");
  w.writeSeries(g, "mode_after", "event", ma, "1", "model mode after the event");
  w.writeSeries(g, "detail", "event", detail, "1",
                "beta''_free in rad/s^2 (stick, graze, release) or |alpha| in rad (aero_switch); 0 otherwise");
  w.write2D(g, "y_before", {"event", "state"}, yb, "mixed", "state just before the event (units: state:units_list)");
  w.write2D(g, "y_after", {"event", "state"}, ya, "mixed", "state just after the event (units: state:units_list)");
}

void writeSolver(H5Writer& w, const SolverStats& stats, std::size_t n_events) {
  const std::string g = "solver";
  w.group(g);
  for (const auto& [k, v] : stats.total) w.setDoubleAttr(g, k, v);
  w.setIntAttr(g, "n_segments", static_cast<std::int64_t>(stats.segments.size()));
  w.setIntAttr(g, "n_events", static_cast<std::int64_t>(n_events));
  w.writeScale(g, "segment", indices<std::int64_t>(stats.segments.size()), "1", "integration segment index");
  std::set<std::string> keys;
  for (const auto& seg : stats.segments)
    for (const auto& kv : seg) keys.insert(kv.first);
  for (const auto& k : keys) {
    std::vector<double> v;
    for (const auto& seg : stats.segments) {
      const auto it = seg.find(k);
      v.push_back(it == seg.end() ? std::numeric_limits<double>::quiet_NaN() : it->second);
    }
    w.writeSeries(g, k, "segment", v, statUnits(k), "solver statistic " + k + " per segment (NaN: not reported)");
  }
}

void writeDiagnostics(H5Writer& w, const RunRecord& r) {
  const std::string g = "diagnostics";
  const std::size_t rows = r.eigen.size();
  const std::size_t cols = rows ? static_cast<std::size_t>(r.eigen.front().lambda.size()) : r.names.state_names.size();
  std::vector<double> t, re, im, ratio;
  for (const auto& e : r.eigen) {
    t.push_back(e.t), ratio.push_back(stiffnessRatio(e.lambda));
    for (const auto& l : e.lambda) re.push_back(l.real()), im.push_back(l.imag());
  }
  w.writeScale(g, "time_diag", t, "s", "time of the eigenvalue sample");
  w.writeScale(g, "eig_index", indices<std::int64_t>(cols), "1", "eigenvalue index");
  w.setDoubleAttr(g, "eigen_dt", r.eigen_dt);
  w.write2D(g, "eig_re", {"time_diag", "eig_index"}, re, "1/s", "real part of the Jacobian eigenvalues");
  w.write2D(g, "eig_im", {"time_diag", "eig_index"}, im, "1/s", "imaginary part of the Jacobian eigenvalues");
  w.writeSeries(g, "stiffness_ratio", "time_diag", ratio, "1", "max|Re| / min|Re| over the decaying eigenvalues");
}

}  // namespace

std::string perSecond(const std::string& u) {
  if (u == "s") return "1";
  if (u.size() > 2 && u.compare(u.size() - 2, 2, " s") == 0) return u.substr(0, u.size() - 2);
  const auto caret = u.rfind("s^");
  if (caret != std::string::npos && caret > 0 && (u[caret - 1] == ' ' || u[caret - 1] == '/')) {
    const int p = std::stoi(u.substr(caret + 2)) + (u[caret - 1] == ' ' ? -1 : 1);
    const std::string head = u.substr(0, caret);
    return head + (p == 1 ? "s" : "s^" + std::to_string(p));
  }
  if (u.size() > 2 && u.compare(u.size() - 2, 2, "/s") == 0) return u + "^2";
  return u + "/s";
}

void writeRunH5(const std::string& path, const RunRecord& rec, const SolverStats& stats, const RunStatusInfo& status,
                const std::map<std::string, std::string>& config_attrs, const ProvenanceAttrs& prov) {
  checkRecord(path, rec);
  checkStatus(path, status);
  H5Writer w(path);
  writeRoot(w, status, prov);
  writeTrajectory(w, rec);
  writeSteps(w, rec.steps);
  writeEvents(w, path, rec);
  writeSolver(w, stats, rec.events.size());
  if (rec.eigen_dt > 0) writeDiagnostics(w, rec);
  w.group("config");
  for (const auto& [k, v] : config_attrs) w.setStringAttr("config", k, v);
  w.commit();
}

}  // namespace lvsim
