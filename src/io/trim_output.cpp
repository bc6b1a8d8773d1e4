#include "lvsim/io/trim_output.hpp"

#include <cstdint>
#include <functional>

#include "lvsim/io/h5file.hpp"

namespace lvsim {

namespace {

template <class T>
std::vector<T> field(const TrimTable& tt, const std::function<T(const TrimResult&)>& f) {
  std::vector<T> v;
  for (const TrimResult& p : tt.points) v.push_back(f(p));
  return v;
}

void checkTable(const std::string& path, const TrimTable& tt) {
  if (tt.points.empty()) throw OutputError(path, "", "no trim points");
  if (tt.output_names.size() != tt.output_units.size()) throw OutputError(path, "", "output names and units differ in number");
  for (const TrimResult& p : tt.points)
    if (static_cast<std::size_t>(p.outputs.values().size()) != tt.output_names.size())
      throw OutputError(path, "/trim", "a trim point has the wrong number of outputs");
}

void writeRoot(H5Writer& w, const TrimTable& tt, const ProvenanceAttrs& prov) {
  writeProvenance(w, prov);  // input texts as datasets (io/h5file.hpp)
  w.setStringAttr("/", "trim_kind", toString(tt.spec.kind));
  w.setDoubleAttr("/", "drift", tt.spec.drift);
  w.setDoubleAttr("/", "drift_rate", tt.spec.drift_rate);
  w.setStringAttr("/", "nonlinear_solver", "KINSOL, Newton with KIN_LINESEARCH, analytic Jacobian, dense LU");
  w.setDoubleAttr("/", "fnormtol", tt.spec.kinsol.fnormtol);
  w.setDoubleAttr("/", "scsteptol", tt.spec.kinsol.scsteptol);
  w.setIntAttr("/", "max_iter", tt.spec.kinsol.max_iter);
  w.setStringAttr("/", "status", "ok");  // a failed trim writes no file
}

void writeTrimGroup(H5Writer& w, const TrimTable& tt) {
  const std::string g = "trim";
  w.writeScale(g, "time", field<double>(tt, [](const TrimResult& p) { return p.t; }), "s",
               "frozen flight time of the trim");
  for (std::size_t j = 0; j < tt.output_names.size(); ++j) {
    const auto col = static_cast<Eigen::Index>(j);
    w.writeSeries(g, tt.output_names[j], "time", field<double>(tt, [col](const TrimResult& p) { return p.outputs.values()(col); }),
                  tt.output_units[j], "trimmed " + tt.output_names[j]);
  }
  w.writeSeries(g, "Y_ddot", "time", field<double>(tt, [](const TrimResult& p) { return p.Y_ddot; }), "m/s^2",
                "lateral drift acceleration left by the trim (0 for the full equilibrium)");
  w.writeSeries(g, "mode", "time", field<std::int32_t>(tt, [](const TrimResult& p) { return p.mode; }), "1",
                "model mode at the trim (gimbal side + 3 * aero table regime)");
}

// KINSOL's report per time, beside the trim (one dimension: xarray reads one group at a time).
void writeSolverReport(H5Writer& w, const TrimTable& tt) {
  const std::string g = "trim";
  auto count = [&](const char* name, const std::function<std::int32_t(const TrimResult&)>& f, const std::string& ln) {
    w.writeSeries(g, name, "time", field<std::int32_t>(tt, f), "1", ln);
  };
  count("kinsol_flag", [](const TrimResult& p) { return p.kinsol.flag; }, "KINSOL return flag of the last solve");
  w.setInt32ArrayAttr(g + "/kinsol_flag", "flag_values", {0, 1});
  w.setStringAttr(g + "/kinsol_flag", "flag_meanings", "KIN_SUCCESS KIN_INITIAL_GUESS_OK");
  count("iterations", [](const TrimResult& p) { return static_cast<std::int32_t>(p.kinsol.iterations); },
        "Newton iterations of the last solve");
  count("residual_evals", [](const TrimResult& p) { return static_cast<std::int32_t>(p.kinsol.residual_evals); },
        "residual evaluations of the last solve");
  count("jacobian_evals", [](const TrimResult& p) { return static_cast<std::int32_t>(p.kinsol.jacobian_evals); },
        "Jacobian evaluations of the last solve");
  count("backtracks", [](const TrimResult& p) { return static_cast<std::int32_t>(p.kinsol.backtracks); },
        "line-search backtracks of the last solve");
  count("solves", [](const TrimResult& p) { return p.solves; }, "KINSOL solves (1 + gimbal/aero mode changes)");
  w.writeSeries(g, "fnorm_initial", "time", field<double>(tt, [](const TrimResult& p) { return p.kinsol.fnorm_initial; }),
                "1", "max scaled residual at the initial guess of the last solve");
  w.writeSeries(g, "fnorm", "time", field<double>(tt, [](const TrimResult& p) { return p.kinsol.fnorm; }), "1",
                "max scaled residual at the trim (fscale: 1 / largest term of each equation)");
}

}  // namespace

void writeTrimH5(const std::string& path, const TrimTable& tt, const std::map<std::string, std::string>& config_attrs,
                 const ProvenanceAttrs& prov) {
  checkTable(path, tt);
  H5Writer w(path);
  writeRoot(w, tt, prov);
  writeTrimGroup(w, tt);
  writeSolverReport(w, tt);
  w.group("config");
  for (const auto& [k, v] : config_attrs) w.setStringAttr("config", k, v);
  w.commit();
}

}  // namespace lvsim
