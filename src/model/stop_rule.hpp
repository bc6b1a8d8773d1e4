#pragma once
// The gimbal stop's rule (equations-notes §5, integrator-notes §2.6 item 7; docs/rkg.md): one choice
// that two layers read. The model reads whether the stop is a hybrid event (held, located) or the
// 1967 program's literal clamp (clamp1967: free equations, postStep() clamps after every step); the
// fixed-step RKG path reads how it treats a witness crossing inside a step:
// held: witnesses tested at step ends, the event handled at the step end (O(dt) event error).
// located: the crossing located inside the step by re-integration, the step shortened onto it.
// clamp1967: as held, plus the model's postStep() hook after every step (an RKG study mode).
// CVODE and ARKODE locate every event by root finding; they take the default, held.
#include <string>
#include <utility>
#include <vector>

namespace lvsim {

enum class StopRule { held, located, clamp1967 };

// The rule's names as case files, study files and run files spell them (one table for parsing and
// printing): "held", "located", "1967-clamp".
const std::vector<std::pair<const char*, StopRule>>& stopRuleNames();

// A name of stopRuleNames(); throws std::invalid_argument otherwise.
StopRule parseStopRule(const std::string& name);
std::string toString(StopRule rule);

}  // namespace lvsim
