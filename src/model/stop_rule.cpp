#include "lvsim/model/stop_rule.hpp"

#include <stdexcept>

namespace lvsim {

const std::vector<std::pair<const char*, StopRule>>& stopRuleNames() {
  static const std::vector<std::pair<const char*, StopRule>> names{
      {"held", StopRule::held}, {"located", StopRule::located}, {"1967-clamp", StopRule::clamp1967}};
  return names;
}

StopRule parseStopRule(const std::string& name) {
  std::string list;
  for (const auto& [n, r] : stopRuleNames()) {
    if (name == n) return r;
    list += (list.empty() ? "" : ", ") + std::string(n);
  }
  throw std::invalid_argument("unknown stop rule '" + name + "' (expected " + list + ")");
}

std::string toString(StopRule rule) {
  for (const auto& [n, r] : stopRuleNames())
    if (r == rule) return n;
  return "?";
}

}  // namespace lvsim
