#pragma once
// One call from a built problem to a recorded run: the integrator chosen by the case (or the
// caller's own), the driver settings from the case and the problem's span, the run recorder as the
// observer, and the status made from the Solution. The CLI writes the outcome to a run file.
#include <string>

#include "lvsim/sim/integrator.hpp"
#include "lvsim/sim/problem.hpp"
#include "lvsim/sim/run_recorder.hpp"
#include "lvsim/sim/sim_case.hpp"

namespace lvsim {

struct RunOutcome {
  RunRecord record;
  Solution solution;
  RunStatusInfo status;
};

IntegratorSettings settingsOf(const SimCase& c);
DriverOptions driverOf(const SimCase& c, const Problem& p);

// Invalid options throw std::invalid_argument; integration failures are in the outcome's status,
// and so is divergence: every sample is checked (model/divergence.hpp, c.state_bound), and a
// diverged run ends `failed` with flag "diverged", the time and the worst components. `also`, if
// given, observes the run beside the recorder (e.g. a progress line).
RunOutcome simulate(Problem& p, const SimCase& c, Observer* also = nullptr);
RunOutcome simulate(Problem& p, const SimCase& c, Integrator& integrator, Observer* also = nullptr);

}  // namespace lvsim
