#pragma once
// The kinds of the events that cross processes and end in report.json: a fault (FaultEvent:
// swarm-fault and the launcher tell the world what they injected) and a hit (HitEvent: the world
// tells the view what happened). One table each, here: the enumerator, the name the command line,
// the logs, report.json and the view's page use, and the IDL enumerator (idl/FaultEvent.idl,
// idl/HitEvent.idl) in the same place of the list. No DDS: the core classes and the report use
// these; convert.hpp has toMsg/fromMsg, whose static_asserts hold the two lists equal.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace swarmnet {

enum class FaultKind {
  Kill,           ///< an agent killed (SIGKILL): its UAV is lost when its lease runs out
  Restart,        ///< a killed agent started again: it takes its UAV back
  KillPlanner,    ///< the planner killed: the swarm keeps the route it has
  RestartPlanner, ///< the planner started again
  KillWorld,      ///< the world killed: the agents see it gone and hold
  Pause,          ///< an agent stopped (SIGSTOP): lost like a kill, but it may come back
  Resume,         ///< a paused agent continued (SIGCONT): it takes its UAV back
  Crash,          ///< not injected, seen: the launcher reaped an agent that died of its own signal
};

enum class HitKind {
  ThreatEntry, ///< a UAV crossed into a threat's radius
  Collision,   ///< two UAVs came closer than the collision radius
};

/// Each kind with its name, in the order of the enumerators (and of the IDL's).
inline constexpr std::array<std::pair<FaultKind, const char*>, 8> kFaultKinds{{
    {FaultKind::Kill, "kill"},
    {FaultKind::Restart, "restart"},
    {FaultKind::KillPlanner, "kill-planner"},
    {FaultKind::RestartPlanner, "restart-planner"},
    {FaultKind::KillWorld, "kill-world"},
    {FaultKind::Pause, "pause"},
    {FaultKind::Resume, "resume"},
    {FaultKind::Crash, "crash"},
}};
inline constexpr std::array<std::pair<HitKind, const char*>, 2> kHitKinds{{
    {HitKind::ThreatEntry, "threat_entry"},
    {HitKind::Collision, "collision"},
}};

namespace detail {
template <typename E, std::size_t N>
constexpr bool inEnumeratorOrder(const std::array<std::pair<E, const char*>, N>& table) {
  for (std::size_t i = 0; i < N; ++i) {
    if (static_cast<std::size_t>(table[i].first) != i) {
      return false;
    }
  }
  return true;
}
} // namespace detail
// toString indexes the tables by the enumerator's value.
static_assert(detail::inEnumeratorOrder(kFaultKinds), "kFaultKinds: one line per FaultKind, in order");
static_assert(detail::inEnumeratorOrder(kHitKinds), "kHitKinds: one line per HitKind, in order");

inline const char* toString(FaultKind k) { return kFaultKinds[static_cast<std::size_t>(k)].second; }
inline const char* toString(HitKind k) { return kHitKinds[static_cast<std::size_t>(k)].second; }

namespace detail {
template <typename E, std::size_t N>
std::optional<E> parseKind(const std::array<std::pair<E, const char*>, N>& table, std::string_view name) {
  for (const auto& [kind, text] : table) {
    if (name == text) {
      return kind;
    }
  }
  return std::nullopt;
}
template <typename E, std::size_t N>
std::string kindList(const std::array<std::pair<E, const char*>, N>& table) {
  std::string out;
  for (const auto& row : table) {
    out += (out.empty() ? "" : ", ") + std::string(row.second);
  }
  return out;
}
} // namespace detail

/// The kind named `name` ("kill"), or nullopt for a name not in the table.
inline std::optional<FaultKind> parseFaultKind(std::string_view name) { return detail::parseKind(kFaultKinds, name); }
inline std::optional<HitKind> parseHitKind(std::string_view name) { return detail::parseKind(kHitKinds, name); }

/// "kill, restart, ...": the names, for a usage or a refusal message.
inline std::string faultKindNames() { return detail::kindList(kFaultKinds); }
inline std::string hitKindNames() { return detail::kindList(kHitKinds); }

} // namespace swarmnet
