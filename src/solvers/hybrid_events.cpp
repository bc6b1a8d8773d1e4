#include "lvsim/solvers/hybrid_events.hpp"

#include <sstream>
#include <stdexcept>

namespace lvsim {

void validateGuard(const EventGuard& g) {
  if (g.chatter_max_events < 1 || !(g.chatter_window > 0))
    throw std::invalid_argument("driver options: chatter_max_events must be >= 1 and chatter_window > 0");
  if (g.max_switches_per_instant < 1)
    throw std::invalid_argument("driver options: max_switches_per_instant must be >= 1");
}

EventCore::EventCore(HybridOde& model, EventGuard guard, FailureFn fail)
    : model_(model), guard_(guard), fail_(std::move(fail)) {}

std::optional<EventRecord> EventCore::fire(double t, Eigen::VectorXd& y, int witness, int direction) {
  EventRecord ev;
  const Eigen::VectorXd y_before = y;
  const int mode_before = model_.mode();
  const std::string name = model_.witnessName(witness);
  if (!model_.handleWitness(t, y, witness, direction, ev)) return std::nullopt;
  ev.t = t;
  ev.witness = witness;
  ev.witness_name = name;
  ev.direction = direction;
  ev.mode_before = mode_before;
  ev.mode_after = model_.mode();
  ev.y_before = y_before;
  ev.y_after = y;
  return ev;
}

std::vector<EventRecord> EventCore::settle(double t, Eigen::VectorXd& y) {
  std::vector<EventRecord> evs;
  for (;;) {
    EventRecord ev;
    const Eigen::VectorXd y_before = y;
    const int mode_before = model_.mode();
    if (!model_.checkModeExit(t, y, ev)) return evs;
    if (static_cast<int>(evs.size()) >= guard_.max_switches_per_instant) {
      std::ostringstream os;
      os << "chattering: more than " << guard_.max_switches_per_instant
         << " mode switches at one instant (last: " << ev.kind << ", mode " << mode_before << " -> "
         << model_.mode() << ")";
      throw fail_(t, "chattering", os.str());
    }
    ev.t = t;
    ev.witness = -1;
    ev.witness_name.clear();
    ev.direction = 0;
    ev.mode_before = mode_before;
    ev.mode_after = model_.mode();
    ev.y_before = y_before;
    ev.y_after = y;
    evs.push_back(ev);
  }
}

std::vector<EventRecord> EventCore::crossing(double t, Eigen::VectorXd& y, int witness, int direction) {
  std::optional<EventRecord> ev = fire(t, y, witness, direction);
  if (!ev) return {};
  std::vector<EventRecord> evs{*ev};
  for (auto& e : settle(t, y)) evs.push_back(std::move(e));
  return evs;
}

void EventCore::count(const EventRecord& ev) {
  if (ev.kind == "breakpoint") return;
  recent_.push_back(ev.t);
  while (recent_.front() < ev.t - guard_.chatter_window) recent_.pop_front();
  if (static_cast<int>(recent_.size()) > guard_.chatter_max_events) {
    std::ostringstream os;
    os << "chattering: " << recent_.size() << " state events within " << guard_.chatter_window << " s (limit "
       << guard_.chatter_max_events << "; last: " << ev.kind << ")";
    throw fail_(ev.t, "chattering", os.str());
  }
}

}  // namespace lvsim
