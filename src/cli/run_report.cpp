#include "lvsim/cli/run_report.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "lvsim/cli/verbosity.hpp"
#include "lvsim/model/format.hpp"

namespace lvsim {

void printStateList(std::ostream& os, const ClosedLoopVehicle& model) {
  const auto states = model.stateNames(), state_units = model.stateUnits();
  const auto outputs = model.outputNames(), output_units = model.outputUnits();
  for (std::size_t i = 0; i < states.size(); ++i) os << "state  " << states[i] << "  " << state_units[i] << "\n";
  for (std::size_t i = 0; i < outputs.size(); ++i)
    if (std::find(states.begin(), states.end(), outputs[i]) == states.end())
      os << "output  " << outputs[i] << "  " << output_units[i] << "\n";
}

void warnPlaceholders(std::ostream& os, const RunSetup& s) {
  if (s.placeholders.empty() || verbosity() == Verbosity::quiet) return;
  const auto vehicle = std::count_if(s.placeholders.begin(), s.placeholders.end(),
                                     [](const std::string& p) { return p.rfind("vehicle ", 0) == 0; });
  const bool wind = static_cast<std::size_t>(vehicle) < s.placeholders.size();
  os << "lvsim run: WARNING: placeholder inputs (not criteria data): " << vehicle << " of the vehicle"
     << (wind ? ", the wind profile" : "") << "; listed in the run file's `placeholders` attribute (-v prints them)\n";
  if (verbosity() == Verbosity::verbose)
    for (const std::string& p : s.placeholders) os << "lvsim run:   placeholder: " << p << "\n";
}

void printWarnings(std::ostream& os, const std::string& cmd, const RunSetup& s) {
  for (const std::string& w : s.warnings) os << "lvsim " << cmd << ": warning: " << w << "\n";
}

ProgressObserver::ProgressObserver(double t_final, double after)
    : t_final_(t_final),
      after_(after),
      tty_(isatty(STDERR_FILENO) == 1),
      enabled_(verbosity() == Verbosity::verbose || (verbosity() == Verbosity::normal && tty_)),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

ProgressObserver::~ProgressObserver() {
  if (printed_ && tty_) std::cerr << "\n";
}

void ProgressObserver::sample(double t, const Eigen::VectorXd&, int, bool) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double wall = std::chrono::duration<double>(now - start_).count();
  if (wall < after_ || std::chrono::duration<double>(now - last_).count() < 1.0) return;
  last_ = now;
  char buf[96];
  std::snprintf(buf, sizeof buf, "lvsim run: t = %.6g / %.6g s, wall %.1f s", t, t_final_, wall);
  // On a terminal the line is rewritten in place; in a log (-v) each report is a line.
  std::cerr << (tty_ ? "\r" : "") << buf << (tty_ ? "" : "\n") << std::flush;
  printed_ = true;
}

}  // namespace lvsim
