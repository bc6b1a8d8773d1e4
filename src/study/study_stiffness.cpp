#include "lvsim/study/study_stiffness.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "lvsim/io/errors.hpp"
#include "lvsim/io/h5file.hpp"
#include "lvsim/io/run_case.hpp"
#include "lvsim/model/format.hpp"
#include "lvsim/sim/linear.hpp"
#include "lvsim/sim/trim.hpp"
#include "lvsim/study/study_run.hpp"

namespace lvsim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Column k: the participation factors of eigenvalue k over the states, summing to 1.
Eigen::MatrixXd participationShares(const EigenDecomposition& d) {
  Eigen::MatrixXd p = d.participation;
  for (Eigen::Index k = 0; k < p.cols(); ++k) {
    const double s = p.col(k).sum();
    if (s > 0 && std::isfinite(s)) p.col(k) /= s;
    else p.col(k).setZero();  // a defective eigenvalue (W not finite) shares nothing
  }
  return p;
}

// Slots at the first time in identifyModes's order: group, then |lambda|, then decreasing Im.
std::vector<int> sortedOrder(const std::vector<Eigenmode>& m) {
  std::vector<int> order(m.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (m[a].group != m[b].group) return m[a].group < m[b].group;
    if (m[a].omega() != m[b].omega()) return m[a].omega() < m[b].omega();
    return m[a].lambda.imag() > m[b].lambda.imag();
  });
  return order;
}

// Index of the frozen time nearest to t (the earlier one on a tie).
std::size_t nearestFrozen(const std::vector<FrozenEigen>& f, double t) {
  std::size_t k = 0;
  for (std::size_t i = 1; i < f.size(); ++i)
    if (std::fabs(f[i].t - t) < std::fabs(f[k].t - t)) k = i;
  return k;
}

// Computes h lambda at every accepted step whose end is sampled (sample_steps: every step's end
// is), on a model of its own (the integrator owns the other).
class StepEigenObserver : public Observer {
 public:
  StepEigenObserver(ClosedLoopVehicle& model, const StiffnessFrozen& frozen, int n_groups)
      : model_(model), frozen_(frozen), groups_(modeGroups(model)), n_groups_(n_groups) {}
  void step(const StepInfo& s) override {
    if (pending_) ++out_.unmatched_steps;
    step_ = s, pending_ = true;
  }
  void sample(double t, const Eigen::VectorXd& y, int mode, bool is_event_sample) override {
    if (!pending_ || is_event_sample || t != step_.t) return;
    pending_ = false;
    model_.setMode(mode);
    model_.jacobian(t, y.data(), J_);
    const EigenDecomposition d = eigenDecompose(J_);
    const std::vector<Eigenmode> modes = modesOf(d, groups_.of_state, n_groups_);
    const std::size_t k = nearestFrozen(frozen_.times, t);
    std::vector<double> share;
    const std::vector<int> match = matchModes(frozen_.times[k].d, d, share);
    out_.t.push_back(t), out_.h.push_back(step_.h), out_.order.push_back(step_.order);
    for (int fi : frozen_.tracks.index[k]) {
      const int si = match[static_cast<std::size_t>(fi)];
      const std::complex<double> hl = step_.h * d.lambda(si);
      out_.hl_re.push_back(hl.real()), out_.hl_im.push_back(hl.imag());
      out_.share.push_back(share[static_cast<std::size_t>(fi)]);
      out_.group.push_back(modes[static_cast<std::size_t>(si)].group);
    }
  }
  StepEigen result() {
    if (pending_) ++out_.unmatched_steps, pending_ = false;
    return std::move(out_);
  }

 private:
  ClosedLoopVehicle& model_;
  const StiffnessFrozen& frozen_;
  ModeGroups groups_;
  int n_groups_;
  StepInfo step_;
  bool pending_ = false;
  Eigen::MatrixXd J_;
  StepEigen out_;
};

std::vector<std::int32_t> indices(std::size_t n) {
  std::vector<std::int32_t> v(n);
  std::iota(v.begin(), v.end(), 0);
  return v;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : " ") + x;
  return s;
}

void setFlags(H5Writer& w, const std::string& dataset, const std::vector<std::string>& names) {
  w.setInt32ArrayAttr(dataset, "flag_values", indices(names.size()));
  w.setStringAttr(dataset, "flag_meanings", joined(names));
}

// The per-step datasets of one run in group `g` (the steps file's root, or /cvode/run_<k>).
void writeSteps(H5Writer& w, const std::string& g, const StepEigen& s, std::size_t n_slots,
                const std::vector<std::string>& group_names) {
  w.writeScale(g, "step", indices(s.t.size()), "1", "accepted step with a sampled end (index)");
  w.writeScale(g, "mode", indices(n_slots), "1", "tracked mode (slot of /frozen)");
  w.writeSeries(g, "t", "step", s.t, "s", "end of the step");
  w.writeSeries(g, "h", "step", s.h, "s", "step size");
  std::vector<std::int32_t> order(s.order.begin(), s.order.end());
  w.writeSeries(g, "order", "step", order, "1", "method order of the step");
  w.write2D(g, "hl_re", {"step", "mode"}, s.hl_re, "1", "Re(h lambda), lambda of the Jacobian at the step's end");
  w.write2D(g, "hl_im", {"step", "mode"}, s.hl_im, "1", "Im(h lambda)");
  w.write2D(g, "track_share", {"step", "mode"}, s.share, "1",
            "eigenvector share of the match to the nearest frozen time's mode (1: the same eigenvector)");
  std::vector<double> group(s.group.begin(), s.group.end());
  w.write2D(g, "group", {"step", "mode"}, group, "1", "mode group of the step's eigenvalue (code)");
  setFlags(w, g + "/group", group_names);
  w.setIntAttr(g, "unmatched_steps", s.unmatched_steps);
}

void writeFrozen(H5Writer& w, const StiffnessFrozen& f) {
  const std::string g = "frozen";
  const std::size_t nt = f.times.size(), n = f.tracks.index.front().size();
  std::vector<double> t, ratio, ratio_c, lmax, dropped, kept;
  std::vector<std::int32_t> trim_mode;
  std::vector<double> re, im, omega, zeta, group, share, track;
  for (std::size_t k = 0; k < nt; ++k) {
    const FrozenEigen& e = f.times[k];
    t.push_back(e.t), ratio.push_back(e.ratio), ratio_c.push_back(e.ratio_cascade), lmax.push_back(e.lambda_max);
    dropped.push_back(e.gap.max_dropped), kept.push_back(e.gap.min_kept), trim_mode.push_back(e.mode);
    for (std::size_t j = 0; j < n; ++j) {
      const Eigenmode& m = e.modes[static_cast<std::size_t>(f.tracks.index[k][j])];
      re.push_back(m.lambda.real()), im.push_back(m.lambda.imag()), omega.push_back(m.omega());
      zeta.push_back(m.zeta()), group.push_back(m.group), share.push_back(m.share);
      track.push_back(f.tracks.share[k][j]);
    }
  }
  w.writeScale(g, "time", t, "s", "frozen time");
  w.writeScale(g, "mode", indices(n), "1", "tracked mode (slot; labels in the attribute mode_labels)");
  std::vector<std::string> labels;
  std::vector<int> count(f.group_names.size(), 0);
  for (std::size_t j = 0; j < n; ++j) {  // "bending_1:1", its conjugate (Im < 0 at t0, next in order) "bending_1:1*"
    const Eigenmode& m = f.times.front().modes[static_cast<std::size_t>(f.tracks.index[0][j])];
    int& c = count[static_cast<std::size_t>(m.group)];
    if (m.lambda.imag() >= 0) ++c;
    labels.push_back(f.group_names[static_cast<std::size_t>(m.group)] + ":" + std::to_string(c) + (m.lambda.imag() < 0 ? "*" : ""));
  }
  w.setStringAttr(g, "mode_labels", joined(labels));
  w.write2D(g, "re", {"time", "mode"}, re, "1/s", "Re(lambda) of the tracked mode");
  w.write2D(g, "im", {"time", "mode"}, im, "1/s", "Im(lambda) of the tracked mode");
  w.write2D(g, "omega", {"time", "mode"}, omega, "rad/s", "|lambda| (natural frequency)");
  w.write2D(g, "zeta", {"time", "mode"}, zeta, "1", "damping ratio -Re(lambda)/|lambda|");
  w.write2D(g, "group", {"time", "mode"}, group, "1", "mode group by participation share (code)");
  setFlags(w, g + "/group", f.group_names);
  w.write2D(g, "group_share", {"time", "mode"}, share, "1", "the group's fraction of the mode's participation factors");
  w.write2D(g, "track_share", {"time", "mode"}, track, "1",
            "eigenvector share of the match to the previous time (matchModes; 1 at the first time)");
  w.writeSeries(g, "stiffness_ratio", "time", ratio, "1",
                "max|Re| / min|Re| over the eigenvalues with Re < -eigen_rounding_tol max|lambda| (LU path)");
  w.writeSeries(g, "stiffness_ratio_cascade", "time", ratio_c, "1",
                "the same for the Jacobian of the Appendix B cascade (RKG's path), same state and mode");
  w.writeSeries(g, "lambda_max", "time", lmax, "1/s", "max |lambda|");
  w.writeSeries(g, "max_dropped_rel", "time", dropped, "1",
                "largest |Re| / max|lambda| of the eigenvalues dropped as rounding-level (NaN: none)");
  w.writeSeries(g, "min_kept_rel", "time", kept, "1", "smallest |Re| / max|lambda| of the kept eigenvalues (NaN: none)");
  w.writeSeries(g, "trim_mode", "time", trim_mode, "1", "the model's mode at the drift trim (gimbal side + 3 aero table)");
  w.setDoubleAttr(g, "eigen_rounding_tol", kEigenRoundingTol);
}

}  // namespace

std::vector<int> matchModes(const EigenDecomposition& prev, const EigenDecomposition& next, std::vector<double>& share) {
  const Eigen::Index n = prev.lambda.size();
  if (next.lambda.size() != n) throw std::invalid_argument("match modes: decompositions of different sizes");
  const Eigen::MatrixXd a = participationShares(prev), b = participationShares(next);
  struct Pair {
    double s;
    int i, j;
  };
  std::vector<Pair> pairs;
  pairs.reserve(static_cast<std::size_t>(n * n));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const bool opposite = prev.lambda(i).imag() * next.lambda(j).imag() < 0;
      pairs.push_back({opposite ? 0.0 : a.col(i).cwiseMin(b.col(j)).sum(), i, j});
    }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) {
    if (x.s != y.s) return x.s > y.s;
    return x.i != y.i ? x.i < y.i : x.j < y.j;
  });
  std::vector<int> match(static_cast<std::size_t>(n), -1);
  std::vector<bool> taken(static_cast<std::size_t>(n), false);
  share.assign(static_cast<std::size_t>(n), 0.0);
  for (const Pair& p : pairs) {
    if (match[static_cast<std::size_t>(p.i)] >= 0 || taken[static_cast<std::size_t>(p.j)]) continue;
    match[static_cast<std::size_t>(p.i)] = p.j, share[static_cast<std::size_t>(p.i)] = p.s;
    taken[static_cast<std::size_t>(p.j)] = true;
  }
  return match;
}

ModeTracks trackModes(const std::vector<EigenDecomposition>& d, const std::vector<int>& order) {
  ModeTracks tr;
  if (d.empty()) return tr;
  tr.index.push_back(order);
  tr.share.emplace_back(order.size(), 1.0);
  for (std::size_t k = 1; k < d.size(); ++k) {
    std::vector<double> share;
    const std::vector<int> match = matchModes(d[k - 1], d[k], share);
    std::vector<int> idx;
    std::vector<double> sh;
    for (int prev : tr.index.back())
      idx.push_back(match[static_cast<std::size_t>(prev)]), sh.push_back(share[static_cast<std::size_t>(prev)]);
    tr.index.push_back(std::move(idx)), tr.share.push_back(std::move(sh));
  }
  return tr;
}

RoundingGap roundingGap(const Eigen::VectorXcd& lambda) {
  RoundingGap g{kNaN, kNaN};
  if (lambda.size() == 0) return g;
  const double lmax = lambda.cwiseAbs().maxCoeff();
  for (const auto& l : lambda) {
    const double r = -l.real() / lmax;  // > 0: decaying
    if (r > kEigenRoundingTol) g.min_kept = std::isnan(g.min_kept) ? r : std::min(g.min_kept, r);
    else if (r >= -kEigenRoundingTol) g.max_dropped = std::isnan(g.max_dropped) ? std::fabs(r) : std::max(g.max_dropped, std::fabs(r));
  }
  return g;
}

StiffnessFrozen frozenEigen(const StudySpec& spec, const DataProgramResult& data) {
  Problem lu = buildCaseProblem(spec.base, data);
  RunCase cc = spec.base;  // the cascade path: an RKG case builds the Appendix B cascade
  cc.solver = SolverKind::Rkg, cc.rkg_coefficients = RkgCoefficients::Exact;
  Problem cascade = buildCaseProblem(cc, data);
  const ModeGroups groups = modeGroups(*lu.model);
  const int ng = static_cast<int>(groups.names.size());
  const TrimSpec trim;  // the drift trim with drift and drift rate 0: the point of lvsim linearize
  StiffnessFrozen out;
  out.group_names = groups.names;
  std::vector<EigenDecomposition> decs;
  for (double t : spec.frozen_times) {
    FrozenEigen f;
    f.t = t;
    TrimResult tr;
    try {
      tr = trimAt(*lu.model, t, trim);  // leaves the model in the trim's mode
    } catch (const TrimError& e) {
      throw InputError(spec.file, "times", 0, "no drift trim at t = " + formatNumber(t, 10) + " s: " + e.what());
    }
    f.mode = tr.mode;
    Eigen::MatrixXd J;
    lu.model->jacobian(t, tr.y.data(), J);
    f.d = eigenDecompose(J);
    f.modes = modesOf(f.d, groups.of_state, ng);
    f.ratio = stiffnessRatio(f.d.lambda);
    f.lambda_max = f.d.lambda.cwiseAbs().maxCoeff();
    f.gap = roundingGap(f.d.lambda);
    cascade.model->setMode(tr.mode);
    cascade.model->jacobian(t, tr.y.data(), J);
    f.ratio_cascade = stiffnessRatio(Eigen::EigenSolver<Eigen::MatrixXd>(J, false).eigenvalues());
    decs.push_back(f.d);
    out.times.push_back(std::move(f));
  }
  out.tracks = trackModes(decs, sortedOrder(out.times.front().modes));
  return out;
}

StiffnessRunner::StiffnessRunner(const StudySpec& spec, const DataProgramResult& data, const StiffnessFrozen& frozen,
                                 std::string runs_dir)
    : spec_(spec), data_(data), frozen_(frozen), dir_(std::move(runs_dir)) {}

std::string StiffnessRunner::stepsPath(const StudyMethod& m) const { return dir_ + "/" + runKey(m) + ".steps.h5"; }

StudyRunResult StiffnessRunner::operator()(const StudyMethod& m) const {
  RunCase c = studyCase(spec_, m, {});  // the scalar atol (readStudy allows no other here)
  c.driver.sample_steps = true;         // every accepted step's end is sampled: its state for J
  Problem eval = buildCaseProblem(c, data_);
  StepEigenObserver obs(*eval.model, frozen_, static_cast<int>(frozen_.group_names.size()));
  const SimulatedRun r = simulate(c, data_, &obs);
  const StepEigen steps = obs.result();
  H5Writer w(stepsPath(m));
  writeSteps(w, "/", steps, frozen_.tracks.index.front().size(), frozen_.group_names);
  w.commit();
  StudyRunResult out;
  out.ok = r.status.ok;
  out.message = r.status.message;
  out.failure_time = r.status.ok ? kNaN : r.status.failure_time;
  out.cpu_s = r.cpu_s;
  out.stats = runCosts(r);
  out.stats["unmatched_steps"] = static_cast<double>(steps.unmatched_steps);
  out.errors.fill({kNaN, kNaN, kNaN, kNaN, kNaN});  // a stiffness study has no reference
  return out;
}

StepEigen readStepEigen(const std::string& path) {
  const H5Reader f(path);
  StepEigen s;
  s.t = f.readSeries("/t"), s.h = f.readSeries("/h");
  for (std::int64_t q : f.readIntSeries("/order")) s.order.push_back(static_cast<int>(q));
  s.hl_re = f.read2D("/hl_re").data, s.hl_im = f.read2D("/hl_im").data, s.share = f.read2D("/track_share").data;
  for (double g : f.read2D("/group").data) s.group.push_back(static_cast<int>(g));
  s.unmatched_steps = static_cast<long>(f.intAttr("/", "unmatched_steps"));
  return s;
}

void writeStiffnessH5(const std::string& path, const StudySpec& spec, const StiffnessFrozen& frozen,
                      const std::vector<StudyMethod>& runs, const std::vector<StudyRunResult>& results,
                      const std::vector<StepEigen>& steps, const ProvenanceAttrs& prov) {
  H5Writer w(path);
  writeProvenance(w, prov);
  w.setStringAttr("/", "study_kind", spec.kind);
  w.setStringAttr("/", "study_file", spec.file);
  w.setStringAttr("/", "case_file", spec.base.file);
  w.setDoubleAttr("/", "t0", spec.base.t0);
  w.setDoubleAttr("/", "t_final", spec.base.t_final);
  w.setDoubleAttr("/", "scalar_atol", spec.scalar_atol);
  w.setIntAttr("/", "n_runs", static_cast<std::int64_t>(runs.size()));
  std::string failed;
  std::int64_t n_failed = 0;
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (!results[i].ok) ++n_failed, failed += (failed.empty() ? "" : "\n") + describe(runs[i]) + ": " + results[i].message;
  w.setIntAttr("/", "n_failed", n_failed);
  w.setStringAttr("/", "failed_runs", failed);
  for (const auto& [k, v] : runCaseAttributes(spec.base)) w.setStringAttr("/", "case." + k, v);
  writeFrozen(w, frozen);
  const std::string g = "cvode";
  w.writeScale(g, "run", indices(runs.size()), "1", "CVODE run (settings in run_labels; per-step data in run_<k>)");
  std::vector<std::int8_t> method;
  std::vector<double> rtol, status;
  std::string labels;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    method.push_back(runs[i].method == CvodeMethod::bdf), rtol.push_back(runs[i].rtol);
    status.push_back(results[i].ok ? 1.0 : 0.0);
    labels += (labels.empty() ? "" : ";") + describe(runs[i]);
  }
  w.writeSeries(g, "method", "run", method, "1", "CVODE linear multistep method");
  w.setInt8ArrayAttr(g + "/method", "flag_values", {0, 1});
  w.setStringAttr(g + "/method", "flag_meanings", "adams bdf");  // study_file.cpp's kMethod order
  w.writeSeries(g, "rtol", "run", rtol, "1", "relative tolerance (atol: the study's scalar atol)");
  w.writeSeries(g, "status", "run", status, "1", "1 ok, 0 failed");
  w.setStringAttr(g, "run_labels", labels);
  for (const char* k : {"steps", "rhs_evals", "jac_evals", "lin_setups", "err_test_fails", "nonlin_conv_fails",
                        "events", "segments", "unmatched_steps"}) {
    std::vector<double> v;
    for (const StudyRunResult& r : results) v.push_back(r.stats.count(k) ? r.stats.at(k) : kNaN);
    w.writeSeries(g, k, "run", v, "1", std::string("solver statistic ") + k);
  }
  for (std::size_t i = 0; i < runs.size(); ++i)
    writeSteps(w, g + "/run_" + std::to_string(i), steps[i], frozen.tracks.index.front().size(), frozen.group_names);
  w.commit();
}

}  // namespace lvsim
