#pragma once
// What `lvsim run` tells the user besides the run file: the state and output list
// (--list-states), the placeholder warning, the progress line, and the resolved values it adds
// to the file (trigger, placeholders). Kept out of cmd_run.cpp so that the run wiring stays short.
#include <chrono>
#include <iosfwd>
#include <map>
#include <string>

#include "lvsim/io/data_output.hpp"
#include "lvsim/io/run_setup.hpp"
#include "lvsim/solvers/hybrid_driver.hpp"

namespace lvsim {

// One line per state, then per output: "state  beta  rad", "output  alpha  rad" (outputs that
// are states are listed once, as states).
void printStateList(std::ostream& os, const ClosedLoopVehicle& model);

// If any input is marked placeholder: one warning line naming how many and where (not with -q),
// and with -v one line per placeholder input.
void warnPlaceholders(std::ostream& os, const RunSetup& s);

// The setup's warnings (RunSetup::warnings), one line each on `os`: "lvsim CMD: warning: ...".
void printWarnings(std::ostream& os, const std::string& cmd, const RunSetup& s);

// A progress line "lvsim run: t = 12.3 / 160 s, wall 4.2 s" on stderr, rewritten in place at most
// once a second once the run has taken `after` wall seconds; printed when stderr is a terminal
// (or always with -v), never with -q. It observes the run beside the recorder (simulate's `also`).
class ProgressObserver : public Observer {
 public:
  explicit ProgressObserver(double t_final, double after = 3.0);
  ~ProgressObserver() override;  // ends the progress line if one was printed
  void sample(double t, const Eigen::VectorXd& y, int mode, bool is_event_sample) override;

 private:
  double t_final_, after_;
  bool tty_, enabled_, printed_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace lvsim
