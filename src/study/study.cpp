#include "lvsim/study/study.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "lvsim/model/format.hpp"

namespace lvsim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool startsWith(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }

std::string num(double x) { return formatNumber(x, 6); }

const char* methodName(CvodeMethod m) { return m == CvodeMethod::bdf ? "bdf" : "adams"; }

}  // namespace

const char* toString(StateGroup g) {
  switch (g) {
    case StateGroup::all: return "all";
    case StateGroup::rigid: return "rigid";
    case StateGroup::bending: return "bending";
    case StateGroup::slosh: return "slosh";
    case StateGroup::control: return "control";
    case StateGroup::actuator: return "actuator";
  }
  return "?";
}

StateGroup stateGroup(const std::string& n) {
  if (n == "Y" || n == "phi" || n == "Y_dot" || n == "phi_dot") return StateGroup::rigid;
  if (startsWith(n, "eta_")) return StateGroup::bending;
  if (startsWith(n, "Ys_")) return StateGroup::slosh;
  if (n == "beta" || n == "beta_dot" || startsWith(n, "A.")) return StateGroup::actuator;
  if (startsWith(n, "F_") || n == "z_I") return StateGroup::control;
  throw std::invalid_argument("study: state '" + n + "' belongs to no state group");
}

const char* toString(AtolPolicy p) { return p == AtolPolicy::scalar ? "scalar" : "scaled"; }

std::string describe(const StudyMethod& m) {
  if (m.solver == SolverKind::Arkode)
    return "arkode-" + m.table + " rtol=" + num(m.rtol) + " atol=" + toString(m.atol);
  if (m.solver == SolverKind::Rkg)
    return std::string("rkg-") + (m.coefficients == RkgCoefficients::Exact ? "exact" : "tables") +
           " rule=" + toString(m.rule) + " dt=" + num(m.dt);
  return std::string("cvode-") + methodName(m.method) + " rtol=" + num(m.rtol) + " atol=" + toString(m.atol) +
         " jac=" + (m.jacobian == JacobianKind::analytic ? "analytic" : "dq") +
         " ls=" + (m.linear_solver == LinearSolverKind::klu ? "klu" : "dense") + " q=" + std::to_string(m.max_order) +
         " stald=" + (m.stald ? "1" : "0");
}

std::string runKey(const StudyMethod& m) {
  std::string k = describe(m);
  for (char& ch : k)
    if (ch == ' ') ch = '_';
    else if (ch == '=') ch = '-';
  return k;
}

std::string inapplicable(const StudyMethod& m) {
  if (m.solver == SolverKind::Rkg) return m.dt > 0 ? "" : "RKG needs dt > 0";
  if (m.solver == SolverKind::Arkode) return "";
  if (m.linear_solver == LinearSolverKind::klu && m.jacobian != JacobianKind::analytic)
    return "KLU needs the analytic Jacobian";
  if (m.stald && m.method != CvodeMethod::bdf) return "STALD applies to BDF only";
  const int qmax = m.method == CvodeMethod::bdf ? 5 : 12;
  if (m.max_order > qmax) return "max order beyond " + std::to_string(qmax);
  return "";
}

std::vector<StudyMethod> expandGrid(const AccuracyGrid& g, std::size_t* skipped) {
  std::vector<StudyMethod> out;
  std::set<std::string> seen;
  std::size_t n_skipped = 0;
  auto add = [&](const StudyMethod& m) {
    if (!inapplicable(m).empty()) ++n_skipped;
    else if (seen.insert(runKey(m)).second) out.push_back(m);
  };
  for (const CvodeBlock& b : g.blocks)
    for (CvodeMethod meth : b.methods)
      for (AtolPolicy atol : b.atol)
        for (JacobianKind jac : b.jacobian)
          for (LinearSolverKind ls : b.linear_solver)
            for (int q : b.max_order)
              for (bool stald : b.stald)
                for (double rtol : b.rtol) {
                  StudyMethod m;
                  m.solver = SolverKind::Cvode, m.method = meth, m.rtol = rtol, m.atol = atol;
                  m.jacobian = jac, m.linear_solver = ls, m.max_order = q, m.stald = stald;
                  add(m);
                }
  for (RkgCoefficients c : g.rkg_coefficients)
    for (StopRule rule : g.rkg_rules)
      for (double dt : g.rkg_dt) {
        StudyMethod m;
        m.solver = SolverKind::Rkg, m.coefficients = c, m.rule = rule, m.dt = dt;
        add(m);
      }
  if (skipped) *skipped = n_skipped;
  return out;
}

std::array<GroupErrors, kNumStateGroups> groupErrors(const std::vector<std::string>& names, const StateErrors& e) {
  std::array<GroupErrors, kNumStateGroups> out{};
  std::array<double, kNumStateGroups> max_scd{}, max_mescd{}, sum_sq{};
  std::array<int, kNumStateGroups> count{};
  for (std::size_t i = 0; i < names.size(); ++i) {
    const double peak = std::max(e.peak[i], kPeakFloor);
    const double rel = e.max_abs[i] / peak, rms = e.rms[i] / peak, fin = e.final_abs[i] / peak;
    const double bari = e.final_abs[i] / std::fabs(e.final_ref[i]);
    const double mixed = e.final_abs[i] / (e.atol_over_rtol[i] + std::fabs(e.final_ref[i]));
    for (std::size_t g : {std::size_t{0}, static_cast<std::size_t>(stateGroup(names[i]))}) {
      GroupErrors& o = out[g];
      // NaN (a failed or non-finite run) propagates through every max (std::max would drop it).
      auto mx = [](double a, double b) { return std::isnan(a) || std::isnan(b) ? kNaN : std::max(a, b); };
      o.max_rel_peak = mx(o.max_rel_peak, rel);
      o.final_rel_peak = mx(o.final_rel_peak, fin);
      // A component that is exactly zero at T with a zero error does not count (0/0).
      if (!(e.final_abs[i] == 0)) max_scd[g] = mx(max_scd[g], bari);
      max_mescd[g] = mx(max_mescd[g], mixed);
      sum_sq[g] += rms * rms;
      ++count[g];
    }
  }
  for (std::size_t g = 0; g < kNumStateGroups; ++g) {
    if (count[g] == 0) {
      out[g] = {kNaN, kNaN, kNaN, kNaN, kNaN};
      continue;
    }
    out[g].rms_rel = std::sqrt(sum_sq[g] / count[g]);
    out[g].scd = -std::log10(max_scd[g]);
    out[g].mescd = -std::log10(max_mescd[g]);
  }
  return out;
}

double proportionalitySlope(const std::vector<double>& rtol, const std::vector<double>& err, double resolve) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t i = 0; i < rtol.size(); ++i) {
    if (!(std::isfinite(err[i]) && err[i] > 0 && err[i] >= resolve && rtol[i] > 0)) continue;
    const double x = std::log10(rtol[i]), y = std::log10(err[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y, ++n;
  }
  const double det = n * sxx - sx * sx;
  if (n < 2 || det == 0) return kNaN;
  return (n * sxy - sx * sy) / det;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<StudyRunResult> executeStudy(const std::vector<StudyMethod>& runs, int jobs, StudyStore& store,
                                         const StudyRunFn& run, const StudyProgressFn& progress) {
  std::vector<StudyRunResult> results(runs.size());
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (!store.load(runs[i], results[i])) todo.push_back(i);
  const auto t0 = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;  // guards done, error, the store and the progress callback
  std::size_t done = 0;
  std::exception_ptr error;
  auto worker = [&]() {
    for (std::size_t k = next++; k < todo.size() && !stop; k = next++) {
      const std::size_t i = todo[k];
      try {
        StudyRunResult r = run(runs[i]);
        std::lock_guard<std::mutex> lock(mutex);
        store.save(runs[i], r);
        results[i] = std::move(r);
        ++done;
        if (progress)
          progress(done, todo.size(), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        stop = true;
      }
    }
  };
  const int n = std::max(1, std::min<int>(jobs, static_cast<int>(todo.size())));
  std::vector<std::thread> threads;
  for (int j = 1; j < n; ++j) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  return results;
}

namespace {
enum class EventClass { contact, release, aero, none };
EventClass eventClass(const std::string& kind) {
  if (kind == "stick_pos" || kind == "stick_neg" || kind == "graze") return EventClass::contact;
  if (kind == "release") return EventClass::release;
  if (kind == "aero_switch") return EventClass::aero;
  return EventClass::none;
}
}  // namespace

EventErrors eventErrors(const std::vector<TimedEvent>& run, const std::vector<TimedEvent>& ref) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::array<double, 3> err{nan, nan, nan};
  double count_diff = 0;
  for (const char* kind : {"stick_pos", "stick_neg", "graze", "release", "aero_switch"}) {
    std::vector<double> a, b;
    for (const TimedEvent& e : run) if (e.kind == kind) a.push_back(e.t);
    for (const TimedEvent& e : ref) if (e.kind == kind) b.push_back(e.t);
    count_diff += std::fabs(static_cast<double>(a.size()) - static_cast<double>(b.size()));
    double& c = err[static_cast<std::size_t>(eventClass(kind))];
    for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
      c = std::isnan(c) ? std::fabs(a[k] - b[k]) : std::max(c, std::fabs(a[k] - b[k]));
  }
  EventErrors out{err[0], err[1], err[2], nan, count_diff};
  for (double e : err) if (!std::isnan(e)) out.max = std::isnan(out.max) ? e : std::max(out.max, e);
  return out;
}

}  // namespace lvsim
