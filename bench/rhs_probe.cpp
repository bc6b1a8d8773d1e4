// lvsim's closed-loop right-hand side at given states, for the second implementation in
// bench/scipy_peer.py to check itself against (not a benchmark: bench_*.cpp are those).
//   rhs_probe CASE.toml --names          the state names, one a line
//   rhs_probe CASE.toml --wind OUT       the wind angle table the model uses: lines "t alpha_w"
//   rhs_probe CASE.toml --rhs IN OUT     IN: lines "t mode y_1 .. y_n"; OUT: lines "ydot_1 .. ydot_n"
// The case is built as `lvsim run` builds it (buildRun: the Data Program in memory). The model
// is evaluated in the given gimbal mode (setMode) at the given time, with no segment open, so the
// gains are the right-continuous ones (as the peer evaluates them). Numbers: 17 significant digits.
// Exit 2 with one line on stderr on any error.
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "lvsim/io/run_setup.hpp"

using namespace lvsim;

namespace {

void writeNames(const ClosedLoopVehicle& model) {
  for (const std::string& n : model.stateNames()) std::printf("%s\n", n.c_str());
}

// The wind angle as buildProblem builds it: the case's source along the Data Program's
// trajectory, knots at the Data Program's nodes (sim/problem.cpp, windAngle).
void writeWind(const RunSetup& s, const std::string& out) {
  std::ofstream f(out);
  const WindAngleSource wind = windAngleSource(s.run_case);
  if (!wind) {
    f << "# calm\n";
    return;
  }
  std::vector<double> times;
  for (const PhysicalPoint& p : s.data.points) times.push_back(p.t);
  std::string description;
  const Table1D a = wind(trajectoryOf(s.data), times, description);
  if (a.interp() != Interp::Linear) throw std::runtime_error("the wind angle table is not linear");
  char line[64];
  for (std::size_t i = 0; i < a.x().size(); ++i) {
    std::snprintf(line, sizeof line, "%.17g %.17g\n", a.x()[i], a.y()[i]);
    f << line;
  }
  if (!f) throw std::runtime_error(out + ": cannot write");
}

void writeRhs(ClosedLoopVehicle& model, const std::string& in, const std::string& out) {
  std::ifstream fin(in);
  if (!fin) throw std::runtime_error(in + ": cannot read");
  std::ofstream fout(out);
  const int n = model.size();
  std::vector<double> y(n), ydot(n);
  std::string text;
  long line_no = 0;
  char num[32];
  while (std::getline(fin, text)) {
    ++line_no;
    if (text.empty() || text[0] == '#') continue;
    std::istringstream ls(text);
    double t;
    int mode;
    ls >> t >> mode;
    for (double& v : y) ls >> v;
    if (!ls) throw std::runtime_error(in + ":" + std::to_string(line_no) + ": need t, mode and " + std::to_string(n) + " states");
    model.setMode(mode);
    model.rhs(t, y.data(), ydot.data());
    for (int i = 0; i < n; ++i) {
      std::snprintf(num, sizeof num, i + 1 < n ? "%.17g " : "%.17g\n", ydot[i]);
      fout << num;
    }
  }
  if (!fout) throw std::runtime_error(out + ": cannot write");
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> a(argv + 1, argv + argc);
  try {
    const bool names = a.size() == 2 && a[1] == "--names", wind = a.size() == 3 && a[1] == "--wind";
    const bool rhs = a.size() == 4 && a[1] == "--rhs";
    if (!names && !wind && !rhs)
      throw std::runtime_error("usage: rhs_probe CASE.toml (--names | --wind OUT | --rhs IN OUT)");
    RunSetup s = buildRun(readRunCase(a[0]));
    if (names) writeNames(*s.model);
    if (wind) writeWind(s, a[2]);
    if (rhs) writeRhs(*s.model, a[2], a[3]);
  } catch (const std::exception& e) {
    std::cerr << "rhs_probe: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
