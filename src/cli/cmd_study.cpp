#include "lvsim/cli/cmd_study.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "lvsim/io/errors.hpp"
#include "lvsim/io/output_provenance.hpp"
#include "lvsim/model/format.hpp"
#include "lvsim/study/study_file.hpp"
#include "lvsim/study/study_run.hpp"
#include "lvsim/study/study_stiffness.hpp"

namespace lvsim {

namespace {

namespace fs = std::filesystem;

struct StudyArgs {
  std::string kind, file, dir;
  int jobs = 0;
  bool no_report = false;
};

std::string clock(double s) {
  const long t = static_cast<long>(s + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

void printProgress(std::size_t done, std::size_t total, double elapsed) {
  const double eta = done > 0 ? elapsed * static_cast<double>(total - done) / static_cast<double>(done) : 0;
  std::cerr << "\rlvsim study: " << done << "/" << total << " runs, elapsed " << clock(elapsed) << ", ETA "
            << clock(eta) << "   " << std::flush;
  if (done == total) std::cerr << "\n";
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void writeTextAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::ofstream(tmp) << text;
  fs::rename(tmp, path);
}

// DIR: created if missing; a DIR holding another study's results is refused (its results would mix).
void prepareDir(const std::string& dir, const std::string& fingerprint) {
  if (fs::exists(dir) && !fs::is_directory(dir)) throw InputError(dir, "-o", 0, "exists and is not a directory");
  fs::create_directories(dir);
  const std::string path = dir + "/study-settings.txt";
  if (fs::exists(path) && readText(path) != fingerprint)
    throw InputError(dir, "-o", 0,
                     "holds the results of a study with other settings (" + path + "); use another directory");
  writeTextAtomically(path, fingerprint);
  // A killed study may have left temporary files (never under a final name): remove them.
  fs::remove_all(dir + "/scratch");
  if (fs::is_directory(dir + "/runs"))
    for (const fs::directory_entry& e : fs::directory_iterator(dir + "/runs"))
      if (e.path().filename().string().find(".tmp") != std::string::npos) fs::remove(e.path());
}

void printReference(const StudySpec& spec, const ReferenceSummary& ref) {
  std::cerr << "lvsim study: reference a = " << describe(spec.reference.methods[0])
            << ", b = " << describe(spec.reference.methods[1]) << ": agreement (max |b - a| / peak) "
            << formatNumber(ref.group_agreement[0], 3);
  for (std::size_t g = 1; g < kNumStateGroups; ++g)
    std::cerr << ", " << toString(static_cast<StateGroup>(g)) << " " << formatNumber(ref.group_agreement[g], 3);
  std::cerr << " (resolve " << formatNumber(spec.reference.resolve, 3) << ")\n";
  const EventErrors& e = ref.event_agreement;
  if (!ref.events.empty())
    std::cerr << "lvsim study: reference events: " << ref.events.size() << ", max |t_b - t_a| "
              << formatNumber(e.max, 3) << " s (contact " << formatNumber(e.contact, 3) << ", release "
              << formatNumber(e.release, 3) << ", aero " << formatNumber(e.aero, 3) << "), count difference "
              << formatNumber(e.count_diff, 3) << "\n";
}

// Figures and the markdown report from the study file (validation/study_report.py).
void writeReport(const std::string& dir) {
  const std::string cmd = std::string("/usr/bin/python3 '") + LVSIM_SOURCE_DIR + "/validation/study_report.py' '" +
                          dir + "/study.h5' '" + dir + "'";
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("figures and report failed: " + cmd);
}

// The stiffness kind: frozen-time eigenvalues (computed at every start: deterministic and cheap),
// then the CVODE runs' h lambda on the executor (stored per run: resume).
void runStiffness(const StudySpec& spec, const std::vector<StudyMethod>& runs, const DataProgramResult& data,
                  const std::string& dir, int jobs, const ProvenanceAttrs& prov) {
  const StiffnessFrozen frozen = frozenEigen(spec, data);
  double lo = frozen.times.front().ratio, hi = lo;
  for (const FrozenEigen& f : frozen.times) lo = std::min(lo, f.ratio), hi = std::max(hi, f.ratio);
  std::cerr << "lvsim study: " << frozen.times.size() << " frozen times, " << frozen.tracks.index.front().size()
            << " tracked modes, stiffness ratio " << formatNumber(lo, 3) << " .. " << formatNumber(hi, 3) << "\n";
  H5StudyStore store(dir + "/runs");
  const StiffnessRunner runner(spec, data, frozen, dir + "/runs");
  const std::vector<StudyRunResult> results = executeStudy(runs, jobs, store, std::cref(runner), printProgress);
  std::vector<StepEigen> steps;
  for (const StudyMethod& m : runs) steps.push_back(readStepEigen(runner.stepsPath(m)));
  writeStiffnessH5(dir + "/study.h5", spec, frozen, runs, results, steps, prov);
}

int runStudyCommand(const StudyArgs& a, int argc, char** argv) {
  const bool existed = fs::exists(a.dir);
  try {
    if (a.kind != "accuracy" && a.kind != "rkg-order" && a.kind != "events" && a.kind != "stiffness")
      throw InputError("", "KIND", 0, "'" + a.kind + "' is not a study kind (accuracy, events, rkg-order, stiffness)");
    if (existed && !fs::is_directory(a.dir)) throw InputError(a.dir, "-o", 0, "exists and is not a directory");
    const StudySpec spec = readStudy(a.file, a.kind);
    std::size_t skipped = 0;
    const std::vector<StudyMethod> runs = expandGrid(spec.grid, &skipped);
    prepareDir(a.dir, studyFingerprint(spec));
    const ProvenanceAttrs prov = makeProvenance(argc, argv, {spec.file, spec.base.file, spec.base.vehicle});
    std::cerr << "lvsim study: " << spec.kind << ", " << runs.size() << " runs (" << skipped
              << " inapplicable settings left out); Data Program of " << spec.base.vehicle << "\n";
    const DataProgramResult data = runCaseDataProgram(spec.base);
    const int jobs = a.jobs > 0 ? a.jobs : std::max(1u, std::thread::hardware_concurrency());
    if (spec.kind == "stiffness") {
      runStiffness(spec, runs, data, a.dir, jobs, prov);
      if (!a.no_report) writeReport(a.dir);
      std::cout << "lvsim study: " << runs.size() << " runs -> " << a.dir << "/study.h5\n";
      return 0;
    }
    const ReferenceSummary ref = prepareReference(spec, data, a.dir + "/reference", prov);
    printReference(spec, ref);
    checkReference(spec, ref);
    H5StudyStore store(a.dir + "/runs");
    const std::string scratch = a.dir + "/scratch";
    fs::create_directories(scratch);
    const StudyRunner runner(spec, data, ref, scratch);
    const std::vector<StudyRunResult> results = executeStudy(runs, jobs, store, std::cref(runner), printProgress);
    fs::remove_all(scratch);
    writeStudyH5(a.dir + "/study.h5", spec, runs, results, ref, skipped, prov);
    if (!a.no_report) writeReport(a.dir);
    std::cout << "lvsim study: " << runs.size() << " runs -> " << a.dir << "/study.h5\n";
    return 0;
  } catch (const InputError& e) {
    if (!existed) fs::remove_all(a.dir);  // nothing half-written: a directory this call made goes
    std::cerr << "lvsim study: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "lvsim study: " << a.file << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

void addStudyCommand(CLI::App& app, int argc, char** argv) {
  auto args = std::make_shared<StudyArgs>();
  CLI::App* sub = app.add_subcommand("study", "Integrator studies on a case: accuracy (work-precision), events (event-time errors), rkg-order (RKG step halving), stiffness (frozen-time eigenvalues, h lambda of CVODE's steps)");
  sub->add_option("kind", args->kind, "study kind: accuracy | events | rkg-order | stiffness")->required();  // checked by readStudy
  sub->add_option("study", args->file, "study file (TOML, docs/study-format.md)")->required();
  sub->add_option("-o,--output", args->dir, "output directory (resumed if it holds this study)")->required();
  sub->add_option("-j,--jobs", args->jobs, "parallel runs (default: the number of cores)")->check(CLI::PositiveNumber);
  sub->add_flag("--no-report", args->no_report, "write DIR/study.h5 only (no figures, no report.md)");
  sub->callback([args, argc, argv]() {
    const int rc = runStudyCommand(*args, argc, argv);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace lvsim
