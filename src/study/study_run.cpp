#include "lvsim/study/study_run.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "lvsim/io/compare.hpp"
#include "lvsim/io/errors.hpp"
#include "lvsim/io/h5file.hpp"
#include "lvsim/io/run_case.hpp"
#include "lvsim/model/format.hpp"
#include "lvsim/sim/simulate.hpp"

namespace lvsim {

namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr long kStudyMaxSteps = 1000000;  // internal steps allowed per output interval

// CPU time of the calling thread (std::clock is the whole process's: wrong with -j > 1).
double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Per state of `names`: the largest |value| over the run file's trajectory and the last value.
void readPeaksAndFinal(const std::string& path, const std::vector<std::string>& names, std::vector<double>& peak,
                       std::vector<double>& final_value) {
  const H5Reader f(path);
  peak.clear(), final_value.clear();
  for (const std::string& n : names) {
    const std::vector<double> v = f.readSeries("/trajectory/" + n);
    double p = 0;
    for (double x : v) p = std::max(p, std::fabs(x));
    peak.push_back(p);
    final_value.push_back(v.empty() ? kNaN : v.back());
  }
}

std::vector<TimedEvent> timedEvents(const std::vector<EventRecord>& ev) {
  std::vector<TimedEvent> out;
  for (const EventRecord& e : ev) out.push_back({e.kind, e.t});
  return out;
}

// The events of a run file (/events/t, /events/kind with its flag_meanings).
std::vector<TimedEvent> readEvents(const std::string& path) {
  const H5Reader f(path);
  std::vector<TimedEvent> out;
  if (!f.exists("/events/t")) return out;
  const std::vector<double> t = f.readSeries("/events/t");
  const std::vector<std::int64_t> kind = f.readIntSeries("/events/kind");
  std::vector<std::string> names;
  std::istringstream is(f.stringAttr("/events/kind", "flag_meanings"));
  for (std::string w; is >> w;) names.push_back(w);
  for (std::size_t i = 0; i < t.size(); ++i) out.push_back({names.at(static_cast<std::size_t>(kind[i])), t[i]});
  return out;
}

// Event-time errors, restarts and chattering-guard hits of one run (the events kind's metrics).
void eventStats(const SimulatedRun& r, const std::vector<TimedEvent>& ref, StatMap& stats) {
  const EventErrors e = r.status.ok ? eventErrors(timedEvents(r.record.events), ref)
                                    : EventErrors{kNaN, kNaN, kNaN, kNaN, kNaN};
  stats["event_err_contact"] = e.contact, stats["event_err_release"] = e.release;
  stats["event_err_aero"] = e.aero, stats["event_err_max"] = e.max, stats["event_count_diff"] = e.count_diff;
  stats["chatter"] = r.status.failure_flag == "chattering" || r.status.message.find("chatter") != std::string::npos;
}

}  // namespace

RunCase studyCase(const StudySpec& spec, const StudyMethod& m, const std::vector<double>& peaks) {
  RunCase c = spec.base;
  c.solver = m.solver;
  if (m.solver == SolverKind::Rkg) {
    c.rkg.dt = m.dt;
    setStopRule(c, m.rule);
    c.rkg_coefficients = m.coefficients;
    return c;
  }
  std::vector<double> atol_vec;
  if (m.atol == AtolPolicy::scaled) {
    if (peaks.empty()) throw std::logic_error("study: scaled atol before the first pass");
    for (double p : peaks) atol_vec.push_back(m.rtol * std::max(p, kPeakFloor));
  }
  if (m.solver == SolverKind::Arkode) {
    ArkodeOptions& o = c.arkode;
    o.table = m.table, o.rtol = m.rtol, o.atol = spec.scalar_atol, o.atol_vec = atol_vec;
    o.max_steps = kStudyMaxSteps;
    return c;
  }
  CvodeOptions& o = c.cvode;
  o.method = m.method, o.rtol = m.rtol, o.jacobian = m.jacobian, o.linear_solver = m.linear_solver;
  o.max_order = m.max_order, o.stald = m.stald;
  o.max_steps = kStudyMaxSteps;  // a study measures the work, it does not cut a run short for it
  o.atol = spec.scalar_atol;
  o.atol_vec = atol_vec;
  return c;
}

SimulatedRun simulate(const RunCase& c, const DataProgramResult& data, Observer* also) {
  Problem p = buildCaseProblem(c, data);
  SimulatedRun out;
  const double cpu0 = threadCpuSeconds();
  RunOutcome run = simulate(p, c, also);
  out.cpu_s = threadCpuSeconds() - cpu0;
  out.record = std::move(run.record);
  out.stats = std::move(run.solution.stats);
  out.status = std::move(run.status);
  return out;
}

StatMap runCosts(const SimulatedRun& r) {
  StatMap out;
  const StatMap& t = r.stats.total;
  for (const char* k : {"steps", "rhs_evals", "rhs_evals_ls", "jac_evals", "lin_setups", "err_test_fails",
                        "nonlin_conv_fails", "root_evals"})
    out[k] = t.count(k) ? t.at(k) : 0.0;
  out["rhs_total"] = out["rhs_evals"] + out["rhs_evals_ls"];
  out["events"] = static_cast<double>(r.record.events.size());
  out["segments"] = static_cast<double>(r.stats.segments.size());
  return out;
}

ReferenceSummary prepareReference(const StudySpec& spec, const DataProgramResult& data, const std::string& dir,
                                  const ProvenanceAttrs& prov) {
  fs::create_directories(dir);
  ReferenceSummary ref;
  ref.file_a = dir + "/a.h5", ref.file_b = dir + "/b.h5";
  const std::string pass1 = dir + "/pass1.h5";
  auto solve = [&](const StudyMethod& m, const std::vector<double>& peaks, const std::string& path,
                   const std::string& key) {
    if (fs::exists(path)) return;  // resume: the same settings wrote it (the study file is in DIR)
    const RunCase c = studyCase(spec, m, peaks);
    const SimulatedRun r = simulate(c, data);
    if (!r.status.ok)
      throw InputError(spec.file, key, 0, "the reference run (" + describe(m) + ") failed: " + r.status.message);
    writeRunH5(path, r.record, r.stats, r.status, runCaseAttributes(c), prov);
  };
  StudyMethod first;
  first.method = CvodeMethod::adams, first.rtol = spec.reference.first_pass_rtol, first.atol = AtolPolicy::scalar;
  solve(first, {}, pass1, "reference.first_pass_rtol");
  ref.names = buildCaseProblem(spec.base, data).model->stateNames();
  std::vector<double> unused;
  readPeaksAndFinal(pass1, ref.names, ref.first_pass_peak, unused);
  solve(spec.reference.methods[0], ref.first_pass_peak, ref.file_a, "reference.a");
  solve(spec.reference.methods[1], ref.first_pass_peak, ref.file_b, "reference.b");
  readPeaksAndFinal(ref.file_a, ref.names, ref.peak, ref.final_value);
  CompareOptions opt;
  opt.variables = ref.names;
  const CompareResult agree = compareRuns(ref.file_b, ref.file_a, opt);
  ref.events = readEvents(ref.file_a);
  ref.event_agreement = eventErrors(readEvents(ref.file_b), ref.events);
  ref.group_agreement.fill(0.0);
  for (const VariableError& v : agree.variables) {
    ref.agreement.push_back(v.max_rel_peak);
    for (std::size_t g : {std::size_t{0}, static_cast<std::size_t>(stateGroup(v.name))})
      ref.group_agreement[g] = std::max(ref.group_agreement[g], v.max_rel_peak);
  }
  return ref;
}

void checkReference(const StudySpec& spec, const ReferenceSummary& ref) {
  const double worst = ref.group_agreement[0];
  if (!(worst <= spec.reference.resolve / 10))
    throw InputError(spec.file, "reference.resolve", 0,
                     "the two reference solutions differ by " + formatNumber(worst, 3) +
                         " of peak, more than resolve/10 = " + formatNumber(spec.reference.resolve / 10, 3) +
                         " (tighten the reference or raise resolve)");
  const double ev_resolve = spec.reference.event_resolve;
  const EventErrors& e = ref.event_agreement;
  if (ev_resolve > 0 && (e.count_diff != 0 || !(std::isnan(e.max) || e.max <= ev_resolve / 10)))
    throw InputError(spec.file, "reference.event_resolve", 0,
                     e.count_diff != 0 ? "the two reference solutions have different event lists (" +
                                             formatNumber(e.count_diff, 3) + " events missed or extra)"
                                       : "the two reference solutions' event times differ by " + formatNumber(e.max, 3) +
                                             " s, more than event_resolve/10 = " + formatNumber(ev_resolve / 10, 3) +
                                             " s (tighten the reference or raise event_resolve)");
}

StudyRunner::StudyRunner(const StudySpec& spec, const DataProgramResult& data, const ReferenceSummary& ref,
                         std::string scratch_dir)
    : spec_(spec), data_(data), ref_(ref), scratch_(std::move(scratch_dir)) {}

StudyRunResult StudyRunner::operator()(const StudyMethod& m) const {
  const RunCase c = studyCase(spec_, m, ref_.first_pass_peak);
  std::vector<double> cpu;
  SimulatedRun r;
  for (int k = 0; k < std::max(1, spec_.repeats); ++k) {
    r = simulate(c, data_);  // deterministic: every repeat computes the same numbers
    cpu.push_back(r.cpu_s);
  }
  StudyRunResult out;
  out.ok = r.status.ok;
  out.message = r.status.message;
  out.failure_time = r.status.ok ? kNaN : r.status.failure_time;
  out.cpu_s = median(cpu);
  out.stats = runCosts(r);
  eventStats(r, ref_.events, out.stats);
  if (!out.ok) {
    out.errors.fill({kNaN, kNaN, kNaN, kNaN, kNaN});
    return out;
  }
  // Errors over time: lvsim compare's metrics on a scratch run file (the reference is file A).
  const std::string path = scratch_ + "/" + runKey(m) + ".run.h5";
  writeRunH5(path, r.record, r.stats, r.status, runCaseAttributes(c), {});
  CompareOptions opt;
  opt.variables = ref_.names;
  const CompareResult cmp = compareRuns(path, ref_.file_a, opt);
  fs::remove(path);
  StateErrors e;
  const Eigen::VectorXd y_end = r.record.y.back();
  for (std::size_t i = 0; i < ref_.names.size(); ++i) {
    const VariableError& v = cmp.variables[i];
    e.max_abs.push_back(v.max_abs), e.rms.push_back(v.rms), e.peak.push_back(v.peak);
    e.final_abs.push_back(std::fabs(y_end(static_cast<Eigen::Index>(i)) - ref_.final_value[i]));
    e.final_ref.push_back(ref_.final_value[i]);
    const double scale = m.solver == SolverKind::Cvode && m.atol == AtolPolicy::scalar
                             ? spec_.scalar_atol / m.rtol
                             : std::max(ref_.first_pass_peak[i], kPeakFloor);
    e.atol_over_rtol.push_back(scale);
  }
  out.errors = groupErrors(ref_.names, e);
  return out;
}

}  // namespace lvsim
