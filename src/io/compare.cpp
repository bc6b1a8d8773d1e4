#include "lvsim/io/compare.hpp"

#include "lvsim/model/format.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>

#include "lvsim/io/errors.hpp"
#include "lvsim/io/h5file.hpp"
#include "lvsim/io/output_file.hpp"

namespace lvsim {

namespace {

const char* const kTraj = "/trajectory/";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string num(double x) { return formatNumber(x, 17); }

std::vector<std::string> splitWords(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::string joinWords(const std::vector<std::string>& w) {
  std::string out;
  for (const auto& s : w) out += (out.empty() ? "" : " ") + s;
  return out;
}

// The run file as compare needs it: time axis, its event-free segments and the events.
struct Run {
  std::string path;
  H5Reader file;
  std::vector<double> t;
  std::vector<std::int64_t> is_event;
  std::vector<std::size_t> seg_begin;  // segment k = [seg_begin[k], seg_begin[k+1]) (last: to t.size())
  std::vector<double> event_t;
  std::vector<std::string> event_kind;
  explicit Run(const std::string& p) : path(p), file(p) {}
};

// A failed or diverged run is no reference and no result to validate, unless asked for.
void requireOkStatus(const Run& r, bool allow_failed) {
  if (allow_failed || !r.file.hasAttr("/", "status")) return;
  const std::string status = r.file.stringAttr("/", "status");
  if (status == "ok") return;
  const std::string msg = r.file.hasAttr("/", "status_message") ? r.file.stringAttr("/", "status_message") : "";
  throw InputError(r.path, "status", 0,
                   "run status is '" + status + "'" + (msg.empty() ? "" : " (" + msg + ")") +
                       "; --allow-failed compares it anyway");
}

void readTime(Run& r) {
  if (!r.file.exists("/trajectory"))
    throw InputError(r.path, "/trajectory", 0, "no such group (not a run file)");
  r.t = r.file.readSeries("/trajectory/time");
  r.is_event = r.file.readIntSeries("/trajectory/is_event_sample");
  if (r.t.empty()) throw InputError(r.path, "/trajectory/time", 0, "has no samples");
  if (r.is_event.size() != r.t.size())
    throw InputError(r.path, "/trajectory/is_event_sample", 0,
                     "has " + std::to_string(r.is_event.size()) + " values, time has " +
                         std::to_string(r.t.size()));
  r.seg_begin = {0};
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    if (!std::isfinite(r.t[i]))
      throw InputError(r.path, "/trajectory/time", 0, "sample " + std::to_string(i) + " is not finite");
    if (i == 0 || r.t[i] > r.t[i - 1]) continue;
    if (r.t[i] < r.t[i - 1])
      throw InputError(r.path, "/trajectory/time", 0, "decreases at sample " + std::to_string(i));
    if (r.is_event[i - 1] == 0 || r.is_event[i] == 0)
      throw InputError(r.path, "/trajectory/time", 0,
                       "repeats t = " + num(r.t[i]) + " at sample " + std::to_string(i) +
                           " outside an event pair (is_event_sample)");
    r.seg_begin.push_back(i);
  }
}

// Code -> name from the CF flag attributes of /events/kind.
std::map<std::int64_t, std::string> kindNames(const Run& r) {
  const std::vector<std::int64_t> codes = r.file.intArrayAttr("/events/kind", "flag_values");
  const std::vector<std::string> names = splitWords(r.file.stringAttr("/events/kind", "flag_meanings"));
  if (codes.size() != names.size())
    throw InputError(r.path, "/events/kind", 0,
                     "flag_values has " + std::to_string(codes.size()) + " entries, flag_meanings " +
                         std::to_string(names.size()));
  std::map<std::int64_t, std::string> out;
  for (std::size_t i = 0; i < codes.size(); ++i) out[codes[i]] = names[i];
  return out;
}

void readEvents(Run& r) {
  if (!r.file.exists("/events")) throw InputError(r.path, "/events", 0, "no such group (not a run file)");
  r.event_t = r.file.readSeries("/events/t");
  const std::vector<std::int64_t> kind = r.file.readIntSeries("/events/kind");
  if (kind.size() != r.event_t.size())
    throw InputError(r.path, "/events/kind", 0,
                     "has " + std::to_string(kind.size()) + " values, /events/t has " +
                         std::to_string(r.event_t.size()));
  const auto names = kindNames(r);
  for (std::int64_t k : kind) {
    const auto it = names.find(k);
    if (it == names.end())
      throw InputError(r.path, "/events/kind", 0, "code " + std::to_string(k) + " is not in flag_values");
    r.event_kind.push_back(it->second);
  }
}

bool isFloat64(const std::string& path, const std::string& dataset) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw InputError(path, "", 0, "cannot open file");
  bool ok = false;
  const hid_t d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
  if (d >= 0) {
    const hid_t type = H5Dget_type(d);
    ok = H5Tget_class(type) == H5T_FLOAT && H5Tget_size(type) == 8;
    H5Tclose(type);
    H5Dclose(d);
  }
  H5Fclose(f);
  return ok;
}

// Float64 trajectory variables of a run: not time, not ddt_*, not flags (flag_values) and not
// gimbal_mode (the float copy of gimbal_flag, a mode indicator rather than a trajectory).
std::vector<std::string> comparableNames(const Run& r) {
  std::vector<std::string> out;
  for (const std::string& n : r.file.datasets("/trajectory")) {
    const std::string p = kTraj + n;
    if (n == "time" || n == "gimbal_mode" || n.rfind("ddt_", 0) == 0 || r.file.hasAttr(p, "flag_values"))
      continue;
    if (isFloat64(r.path, p)) out.push_back(n);
  }
  return out;
}

std::vector<std::string> defaultVariables(const Run& a, const Run& b) {
  const std::vector<std::string> na = comparableNames(a), nb = comparableNames(b);
  std::vector<std::string> out;
  for (const auto& n : na)
    if (std::find(nb.begin(), nb.end(), n) != nb.end()) out.push_back(n);
  return out;
}

struct Series {
  std::string units;
  std::vector<double> y, dydt;  // dydt empty: linear interpolation
};

std::vector<double> readSameLength(const Run& r, const std::string& dataset) {
  if (!r.file.exists(dataset)) throw InputError(r.path, dataset, 0, "no such dataset");
  std::vector<double> v = r.file.readSeries(dataset);
  if (v.size() != r.t.size())
    throw InputError(r.path, dataset, 0,
                     "has " + std::to_string(v.size()) + " values, /trajectory/time has " +
                         std::to_string(r.t.size()));
  return v;
}

Series readVariable(const Run& r, const std::string& name, bool withRates) {
  Series s;
  s.y = readSameLength(r, kTraj + name);
  s.units = r.file.stringAttr(kTraj + name, "units");
  if (withRates && r.file.exists(kTraj + ("ddt_" + name))) s.dydt = readSameLength(r, kTraj + ("ddt_" + name));
  return s;
}

// B at t: the last segment starting at or before t (right-continuous at events), then cubic Hermite
// on the bracketing samples (exact for cubics with exact rates) or linear without rates.
double evaluate(const Run& r, const Series& s, double t) {
  const auto segIt = std::upper_bound(r.seg_begin.begin(), r.seg_begin.end(), t,
                                      [&](double x, std::size_t i) { return x < r.t[i]; });
  const std::size_t k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(segIt - r.seg_begin.begin() - 1, 0));
  const std::size_t lo = r.seg_begin[k];
  const std::size_t hi = k + 1 < r.seg_begin.size() ? r.seg_begin[k + 1] : r.t.size();
  const auto first = r.t.begin() + static_cast<std::ptrdiff_t>(lo);
  const std::size_t j = static_cast<std::size_t>(
      std::upper_bound(first, r.t.begin() + static_cast<std::ptrdiff_t>(hi), t) - r.t.begin());
  if (j >= hi) return s.y[hi - 1];  // t at the segment's last sample
  const std::size_t i = j - 1;      // t[i] <= t < t[j]; j > lo since t >= t[lo]
  const double h = r.t[j] - r.t[i], u = (t - r.t[i]) / h;
  if (s.dydt.empty()) return s.y[i] + u * (s.y[j] - s.y[i]);
  const double v = 1.0 - u;
  return (1.0 + 2.0 * u) * v * v * s.y[i] + u * v * v * h * s.dydt[i] + u * u * (3.0 - 2.0 * u) * s.y[j] -
         u * u * v * h * s.dydt[j];
}

// A's sample indices compared: not event samples, inside [t0, t1], outside the event windows.
std::vector<std::size_t> commonSamples(const Run& a, const Run& b, double t0, double t1, double dtEx) {
  std::vector<double> ev = a.event_t;
  ev.insert(ev.end(), b.event_t.begin(), b.event_t.end());
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < a.t.size(); ++i) {
    const double t = a.t[i];
    if (a.is_event[i] != 0 || t < t0 || t > t1) continue;
    const bool near = dtEx > 0 && std::any_of(ev.begin(), ev.end(), [&](double te) { return std::fabs(t - te) <= dtEx; });
    if (!near) out.push_back(i);
  }
  return out;
}

VariableError metrics(const std::string& name, const std::string& units, const std::vector<double>& t,
                      const std::vector<double>& e, const std::vector<double>& ref) {
  VariableError v{name, units, 0, 0, 0, t.front(), 0, 0};
  double sumSq = 0;
  bool nan = false;
  for (std::size_t i = 0; i < e.size(); ++i) {
    nan = nan || std::isnan(e[i]) || std::isnan(ref[i]);
    if (std::fabs(e[i]) > v.max_abs) {
      v.max_abs = std::fabs(e[i]);
      v.t_max = t[i];
    }
    v.peak = std::max(v.peak, std::fabs(ref[i]));
    sumSq += e[i] * e[i];
  }
  if (nan) return {name, units, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
  v.rms = std::sqrt(sumSq / static_cast<double>(e.size()));
  v.max_rel_peak = v.max_abs == 0 ? 0.0 : (v.peak == 0 ? kInf : v.max_abs / v.peak);
  v.scd = -std::log10(v.max_rel_peak);
  return v;
}

VariableError compareVariable(const Run& a, const Run& b, const std::string& name,
                              const std::vector<std::size_t>& idx, bool refIsB) {
  const Series sa = readVariable(a, name, false), sb = readVariable(b, name, true);
  if (sa.units != sb.units)
    throw InputError(b.path, kTraj + name, 0, "units '" + sb.units + "' differ from '" + sa.units + "' in " + a.path);
  std::vector<double> t, e, ref;
  for (std::size_t i : idx) {
    const double yb = evaluate(b, sb, a.t[i]);
    t.push_back(a.t[i]);
    e.push_back(sa.y[i] - yb);
    ref.push_back(refIsB ? yb : sa.y[i]);
  }
  return metrics(name, sa.units, t, e, ref);
}

std::size_t nearest(const std::vector<double>& ts, double t) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < ts.size(); ++i)
    if (std::fabs(ts[i] - t) < std::fabs(ts[best] - t)) best = i;
  return best;
}

// Events of one run inside [t0, t1], grouped by kind.
std::map<std::string, std::vector<double>> eventsByKind(const Run& r, double t0, double t1) {
  std::map<std::string, std::vector<double>> out;
  for (std::size_t i = 0; i < r.event_t.size(); ++i)
    if (r.event_t[i] >= t0 && r.event_t[i] <= t1) out[r.event_kind[i]].push_back(r.event_t[i]);
  return out;
}

void matchEvents(const Run& a, const Run& b, double t0, double t1, CompareResult& res) {
  auto ea = eventsByKind(a, t0, t1), eb = eventsByKind(b, t0, t1);
  for (const auto& [kind, ta] : ea) {
    const std::vector<double>& tb = eb[kind];
    std::vector<bool> usedB(tb.size(), false);
    for (std::size_t i = 0; i < ta.size(); ++i) {
      const std::size_t j = tb.empty() ? 0 : nearest(tb, ta[i]);
      if (!tb.empty() && nearest(ta, tb[j]) == i) {
        res.events.push_back({kind, ta[i], tb[j], ta[i] - tb[j]});
        usedB[j] = true;
      } else {
        res.unmatched.push_back({kind, 'a', ta[i]});
      }
    }
    for (std::size_t j = 0; j < tb.size(); ++j)
      if (!usedB[j]) res.unmatched.push_back({kind, 'b', tb[j]});
  }
  for (const auto& [kind, tb] : eb)
    if (ea.find(kind) == ea.end())
      for (double t : tb) res.unmatched.push_back({kind, 'b', t});
  std::sort(res.events.begin(), res.events.end(), [](const EventDiff& x, const EventDiff& y) { return x.t_a < y.t_a; });
  std::sort(res.unmatched.begin(), res.unmatched.end(),
            [](const UnmatchedEvent& x, const UnmatchedEvent& y) { return x.t < y.t; });
}

}  // namespace

CompareResult compareRuns(const std::string& pathA, const std::string& pathB, const CompareOptions& opt) {
  if (opt.reference != "a" && opt.reference != "b")
    throw InputError("", "reference", 0, "must be \"a\" or \"b\", got \"" + opt.reference + "\"");
  if (!(opt.exclude_events >= 0))
    throw InputError("", "exclude_events", 0, "must be >= 0, got " + num(opt.exclude_events));
  Run a(pathA), b(pathB);
  for (Run* r : {&a, &b}) {
    requireOkStatus(*r, opt.allow_failed);
    readTime(*r);
    readEvents(*r);
  }
  CompareResult res;
  res.file_a = pathA;
  res.file_b = pathB;
  res.reference = opt.reference;
  res.exclude_events = opt.exclude_events;
  res.t_start = std::max({a.t.front(), b.t.front(), opt.t_min});
  res.t_end = std::min({a.t.back(), b.t.back(), opt.t_max});
  if (!(res.t_start <= res.t_end))
    throw InputError(pathA, "/trajectory/time", 0,
                     "[" + num(a.t.front()) + ", " + num(a.t.back()) + "] s does not overlap " + pathB + " [" +
                         num(b.t.front()) + ", " + num(b.t.back()) + "] s within the requested range");
  const std::vector<std::size_t> idx = commonSamples(a, b, res.t_start, res.t_end, opt.exclude_events);
  if (idx.empty())
    throw InputError(pathA, "/trajectory/time", 0, "no non-event sample left in the common range");
  res.n_samples = idx.size();
  const std::vector<std::string> names = opt.variables.empty() ? defaultVariables(a, b) : opt.variables;
  if (names.empty()) throw InputError(pathA, "/trajectory", 0, "no float64 variable shared with " + pathB);
  for (const std::string& n : names) res.variables.push_back(compareVariable(a, b, n, idx, opt.reference == "b"));
  matchEvents(a, b, opt.t_min, opt.t_max, res);
  return res;
}

void writeCompareCsv(const std::string& path, const CompareResult& r) {
  AtomicTextFile file(path);
  std::ostream& out = file.stream();
  out << "record,name,units,max_abs,max_rel_peak,rms,t_max,scd,peak,t_a,t_b,dt\n";
  for (const auto& v : r.variables)
    out << "variable," << v.name << ',' << v.units << ',' << num(v.max_abs) << ',' << num(v.max_rel_peak) << ','
        << num(v.rms) << ',' << num(v.t_max) << ',' << num(v.scd) << ',' << num(v.peak) << ",,,\n";
  for (const auto& e : r.events)
    out << "event," << e.kind << ",s,,,,,,," << num(e.t_a) << ',' << num(e.t_b) << ',' << num(e.dt) << '\n';
  for (const auto& u : r.unmatched)
    out << "unmatched_" << u.run << ',' << u.kind << ",s,,,,,,," << (u.run == 'a' ? num(u.t) + "," : "," + num(u.t))
        << ",\n";
  file.commit();
}

namespace {

// The unit shared by every variable, else a pointer to the per-variable list.
std::string commonUnits(const CompareResult& r) {
  for (const auto& v : r.variables)
    if (v.units != r.variables.front().units) return "mixed (see variable:units_list)";
  return r.variables.empty() ? "1" : r.variables.front().units;
}

std::vector<std::int64_t> indices(std::size_t n) {
  std::vector<std::int64_t> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<std::int64_t>(i);
  return out;
}

template <class T, class F>
std::vector<double> column(const std::vector<T>& rows, F f) {
  std::vector<double> out;
  for (const auto& x : rows) out.push_back(f(x));
  return out;
}

void writeVariables(H5Writer& w, const CompareResult& r) {
  const auto& v = r.variables;
  w.writeScale("variables", "variable", indices(v.size()), "1", "variable index");
  std::vector<std::string> names, units;
  for (const auto& x : v) {
    names.push_back(x.name);
    units.push_back(x.units);
  }
  w.setStringAttr("/variables/variable", "names", joinWords(names));
  std::string units_list;  // ", "-separated as in run files: units contain spaces ("N m", "rad s")
  for (const auto& u : units) units_list += (units_list.empty() ? "" : ", ") + u;
  w.setStringAttr("/variables/variable", "units_list", units_list);
  const std::string u = commonUnits(r);
  auto series = [&](const char* name, auto f, const std::string& units_, const char* long_name) {
    w.writeSeries("variables", name, "variable", column(v, f), units_, long_name);
  };
  series("max_abs", [](const VariableError& x) { return x.max_abs; }, u, "max |a - b| over the common samples");
  series("max_rel_peak", [](const VariableError& x) { return x.max_rel_peak; }, "1", "max_abs / peak");
  series("rms", [](const VariableError& x) { return x.rms; }, u, "RMS of a - b over the common samples");
  series("t_max", [](const VariableError& x) { return x.t_max; }, "s", "time of max_abs");
  series("scd", [](const VariableError& x) { return x.scd; }, "1", "significant correct digits, -log10(max_rel_peak)");
  series("peak", [](const VariableError& x) { return x.peak; }, u, "max |reference| over the common samples");
}

void writeEvents(H5Writer& w, const CompareResult& r) {
  std::vector<std::string> kinds;
  for (const auto& e : r.events) kinds.push_back(e.kind);
  w.writeScale("events", "event", indices(r.events.size()), "1", "matched event index");
  w.setStringAttr("/events/event", "kinds", joinWords(kinds));
  w.writeSeries("events", "t_a", "event", column(r.events, [](const EventDiff& e) { return e.t_a; }), "s", "event time in A");
  w.writeSeries("events", "t_b", "event", column(r.events, [](const EventDiff& e) { return e.t_b; }), "s", "event time in B");
  w.writeSeries("events", "dt", "event", column(r.events, [](const EventDiff& e) { return e.dt; }), "s", "t_a - t_b");

  kinds.clear();
  std::vector<std::int8_t> run;
  for (const auto& u : r.unmatched) {
    kinds.push_back(u.kind);
    run.push_back(u.run == 'a' ? 0 : 1);
  }
  w.writeScale("unmatched", "unmatched", indices(r.unmatched.size()), "1", "unmatched event index");
  w.setStringAttr("/unmatched/unmatched", "kinds", joinWords(kinds));
  w.writeSeries("unmatched", "t", "unmatched", column(r.unmatched, [](const UnmatchedEvent& u) { return u.t; }), "s",
                "event time");
  w.writeSeries("unmatched", "run", "unmatched", run, "1", "run holding the event");
  w.setInt8ArrayAttr("/unmatched/run", "flag_values", {0, 1});
  w.setStringAttr("/unmatched/run", "flag_meanings", "a b");
}

}  // namespace

void writeCompareH5(const std::string& path, const CompareResult& r, const ProvenanceAttrs& prov) {
  H5Writer w(path);
  writeProvenance(w, prov);
  w.setStringAttr("/", "file_a", r.file_a);
  w.setStringAttr("/", "file_b", r.file_b);
  w.setStringAttr("/", "reference", r.reference);
  w.setDoubleAttr("/", "t_start", r.t_start);
  w.setDoubleAttr("/", "t_end", r.t_end);
  w.setIntAttr("/", "n_samples", static_cast<std::int64_t>(r.n_samples));
  w.setDoubleAttr("/", "exclude_events", r.exclude_events);
  writeVariables(w, r);
  writeEvents(w, r);
  w.commit();
}

void printCompareTable(std::ostream& os, const CompareResult& r) {
  os << "A = " << r.file_a << ", B = " << r.file_b << ", reference " << r.reference << "; t = [" << r.t_start
     << ", " << r.t_end << "] s, " << r.n_samples << " samples";
  if (r.exclude_events > 0) os << ", +-" << r.exclude_events << " s around events excluded";
  os << "\n";
  const auto f = [](double x) {
    std::ostringstream s;
    s << std::setprecision(4) << std::scientific << x;
    return s.str();
  };
  const auto g = [](double x) {
    std::ostringstream s;
    s << std::setprecision(10) << x;
    return s.str();
  };
  os << std::left << std::setw(16) << "variable" << std::setw(10) << "units" << std::right;
  for (const char* h : {"max_abs", "max_rel_peak", "rms", "t_max", "peak"}) os << std::setw(13) << h;
  os << std::setw(7) << "scd" << "\n";
  for (const auto& v : r.variables) {
    os << std::left << std::setw(16) << v.name << std::setw(10) << v.units << std::right;
    for (double x : {v.max_abs, v.max_rel_peak, v.rms, v.t_max, v.peak}) os << std::setw(13) << f(x);
    std::ostringstream scd;
    scd << std::fixed << std::setprecision(2) << v.scd;
    os << std::setw(7) << scd.str() << "\n";
  }
  if (!r.events.empty()) os << "events (matched by kind)      t_a [s]        t_b [s]       dt [s]\n";
  for (const auto& e : r.events)
    os << "  " << std::left << std::setw(14) << e.kind << std::right << std::setw(15) << g(e.t_a)
       << std::setw(15) << g(e.t_b) << std::setw(13) << f(e.dt) << "\n";
  for (const auto& u : r.unmatched)
    os << "  unmatched " << u.kind << " in " << (u.run == 'a' ? "A" : "B") << " at t = " << num(u.t) << " s\n";
}

}  // namespace lvsim
