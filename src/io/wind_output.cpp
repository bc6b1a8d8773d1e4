#include "lvsim/io/wind_output.hpp"

#include <vector>

#include "lvsim/io/h5file.hpp"

namespace lvsim {

void writeWindH5(const std::string& path, const WindSetup& s, const WindExcitation* w, const Table1D* alpha_w,
                 const ProvenanceAttrs& prov) {
  H5Writer out(path);
  writeProvenance(out, prov);
  out.setStringAttr("/", "wind", s.description);
  out.setIntAttr("/", "placeholder", s.placeholder ? 1 : 0);
  const auto& h = s.profile.speed.x();
  out.writeScale("profile", "altitude", h, "m", "altitude");
  out.writeSeries("profile", "speed", "altitude", s.profile.speed.y(), "m/s", "wind speed");
  if (s.profile.hasDirection()) {
    std::vector<double> dir;
    for (double x : h) dir.push_back(s.profile.directionFromAt(x));
    out.writeSeries("profile", "direction_from", "altitude", dir, "deg", "wind direction (from, meteorological)");
  }
  if (w && alpha_w) {
    const auto& t = alpha_w->x();
    std::vector<double> alt, V, chi, Vw;
    for (double x : t) {
      alt.push_back(w->trajectory().altitude(x)), V.push_back(w->trajectory().V(x));
      chi.push_back(w->trajectory().chi_c(x)), Vw.push_back(w->windComponent(alt.back()));
    }
    out.writeScale("alpha_w", "time", t, "s", "flight time");
    out.writeSeries("alpha_w", "altitude", "time", alt, "m", "altitude of the reference trajectory");
    out.writeSeries("alpha_w", "V", "time", V, "m/s", "reference speed");
    out.writeSeries("alpha_w", "chi_c", "time", chi, "rad", "commanded pitch attitude from vertical");
    out.writeSeries("alpha_w", "V_w", "time", Vw, "m/s", "wind component in the plane of the run");
    out.writeSeries("alpha_w", "alpha_w", "time", alpha_w->y(), "rad", "wind angle");
  }
  out.commit();
}

}  // namespace lvsim
