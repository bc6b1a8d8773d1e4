#include "lvsim/cli/verbosity.hpp"

namespace lvsim {

namespace {
Verbosity g_level = Verbosity::normal;

void addFlags(CLI::App& a) {
  // A flag given last wins; -q and -v together are a usage error.
  auto* q = a.add_flag_callback("-q,--quiet", [] { g_level = Verbosity::quiet; },
                                "only errors on stderr; no summary line, warnings or progress");
  auto* v = a.add_flag_callback("-v,--verbose", [] { g_level = Verbosity::verbose; },
                                "details: each placeholder input, the wind resolved, progress also when stderr is not a terminal");
  q->excludes(v);
}
}  // namespace

Verbosity verbosity() { return g_level; }

void addVerbosityFlags(CLI::App& app) {
  addFlags(app);
  for (CLI::App* sub : app.get_subcommands({})) addFlags(*sub);
}

}  // namespace lvsim
