#include "swarmnet/swarm_picture.hpp"

namespace swarmnet {

std::vector<Threat> SwarmPicture::discsAt(double at) const {
  std::vector<Threat> out;
  out.reserve(threats.size());
  for (const ThreatTrack& k : threats) {
    out.push_back(Threat{k.centerAt(at), k.radius});
  }
  return out;
}

bool SwarmPicture::moving() const {
  for (const ThreatTrack& k : threats) {
    if (k.velocity != Vec2::Zero()) {
      return true;
    }
  }
  return false;
}

} // namespace swarmnet
