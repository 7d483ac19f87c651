#pragma once
// Threat events for the unit tests (scenario.hpp's ThreatEvent), built in one line.
#include "swarmnet/scenario.hpp"

#include <cstdint>

namespace swarmnet::test {

inline ThreatEvent addThreat(double t, std::uint32_t id, Vec2 c, double r) {
  ThreatEvent e;
  e.t = t;
  e.kind = ThreatEvent::Kind::Add;
  e.id = id;
  e.threat = {c, r};
  return e;
}
inline ThreatEvent removeThreat(double t, std::uint32_t id) {
  ThreatEvent e;
  e.t = t;
  e.kind = ThreatEvent::Kind::Remove;
  e.id = id;
  return e;
}
inline ThreatEvent moveThreat(double t, std::uint32_t id, Vec2 v) {
  ThreatEvent e;
  e.t = t;
  e.kind = ThreatEvent::Kind::Move;
  e.id = id;
  e.velocity = v;
  return e;
}

} // namespace swarmnet::test
