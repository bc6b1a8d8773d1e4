#include "lvsim/cli/cmd_compare.hpp"

#include <iostream>
#include <memory>

#include "lvsim/cli/validators.hpp"
#include "lvsim/cli/verbosity.hpp"
#include "lvsim/io/errors.hpp"
#include "lvsim/io/output_provenance.hpp"

namespace lvsim {

namespace {

struct CompareArgs {
  std::string a, b, csv, h5;
  std::optional<double> tol;
  CompareOptions opt;
};

int runCompare(const CompareArgs& c, int argc, char** argv) {
  try {
    const CompareResult r = compareRuns(c.a, c.b, c.opt);
    if (verbosity() != Verbosity::quiet) printCompareTable(std::cout, r);  // -q: exit code and files only
    if (!c.csv.empty()) writeCompareCsv(c.csv, r);
    if (!c.h5.empty()) writeCompareH5(c.h5, r, makeProvenance(argc, argv, {}));
    return compareExitCode(r, c.tol, std::cerr);
  } catch (const std::exception& e) {  // InputError 2, OutputError 4: not 1, "tolerance exceeded"
    std::cerr << "lvsim compare: " << e.what() << "\n";
    return exitCodeOf(e);
  }
}

}  // namespace

int compareExitCode(const CompareResult& r, std::optional<double> tol, std::ostream& err) {
  if (!tol) return 0;
  int rc = 0;
  for (const VariableError& v : r.variables)
    if (!(v.max_rel_peak <= *tol)) {  // NaN exceeds
      err << "lvsim compare: " << v.name << ": max_rel_peak " << v.max_rel_peak << " > tol " << *tol
          << " (at t = " << v.t_max << " s)\n";
      rc = kExitTolerance;
    }
  return rc;
}

void addCompareCommand(CLI::App& app, int argc, char** argv) {
  auto c = std::make_shared<CompareArgs>();
  CLI::App* sub = app.add_subcommand("compare", "Errors of run A against run B on common times (scd, RMS, events)");
  sub->add_option("A", c->a, "run file A (HDF5)")->required();
  sub->add_option("B", c->b, "run file B, the reference (HDF5)")->required();
  sub->add_option("--vars", c->opt.variables, "variables to compare (default: all shared)")->delimiter(',');
  sub->add_option("--tol", c->tol, "exit 1 if any max_rel_peak exceeds this")->check(kNonNegative);
  sub->add_option("--csv", c->csv, "also write the table as CSV");
  sub->add_option("--h5", c->h5, "also write the table as HDF5");
  sub->add_option("--exclude-events", c->opt.exclude_events, "drop samples within this many s of any event")
      ->check(kNonNegative);
  sub->add_option("--reference", c->opt.reference, "run whose peak normalises the errors")
      ->check(CLI::IsMember({"a", "b"}));
  sub->add_option("--t-min", c->opt.t_min, "start of the compared range [s]")->check(kFinite);
  sub->add_option("--t-max", c->opt.t_max, "end of the compared range [s]")->check(kFinite);
  sub->add_flag("--allow-failed", c->opt.allow_failed, "compare runs whose status is not ok (default: exit 2)");
  sub->callback([c, argc, argv]() {
    const int rc = runCompare(*c, argc, argv);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace lvsim
