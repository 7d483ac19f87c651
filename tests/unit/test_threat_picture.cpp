// The live threat picture: events applied at their times, threats moving in closed form.
#include "swarmnet/world/threat_picture.hpp"

#include <catch2/catch.hpp>

#include <random>

using swarmnet::Threat;
using swarmnet::ThreatEvent;
using swarmnet::Vec2;
using swarmnet::world::ThreatPicture;

namespace {
ThreatEvent add(double t, std::uint32_t id, Vec2 c, double r) {
  ThreatEvent e;
  e.t = t;
  e.kind = ThreatEvent::Kind::Add;
  e.id = id;
  e.threat = {c, r};
  return e;
}
ThreatEvent remove(double t, std::uint32_t id) {
  ThreatEvent e;
  e.t = t;
  e.kind = ThreatEvent::Kind::Remove;
  e.id = id;
  return e;
}
ThreatEvent move(double t, std::uint32_t id, Vec2 v) {
  ThreatEvent e;
  e.t = t;
  e.kind = ThreatEvent::Kind::Move;
  e.id = id;
  e.velocity = v;
  return e;
}
} // namespace

TEST_CASE("threat picture: events take effect at their time, versions count them", "[threat_picture]") {
  ThreatPicture f({{Vec2(0, 0), 10}, {Vec2(50, 0), 5}}, {add(5.0, 3, Vec2(20, 20), 4), remove(9.0, 1)});
  REQUIRE(f.threats().size() == 2);
  CHECK(f.version() == 1);
  CHECK(f.pendingEvents() == 2);
  CHECK_FALSE(f.update(4.95));
  CHECK(f.threats().size() == 2);
  // A tick time that rounds a hair below the event's time still counts (100 * 0.05 in binary).
  CHECK(f.update(5.0 - 1e-12));
  REQUIRE(f.threats().size() == 3);
  CHECK(f.version() == 2);
  CHECK(f.threats()[2].id == 3);
  CHECK(f.threats()[2].disc.center == Vec2(20, 20));
  CHECK(f.threats()[2].disc.radius == 4);
  CHECK_FALSE(f.update(8.0));
  CHECK(f.update(9.0));
  REQUIRE(f.threats().size() == 2);
  CHECK(f.threats()[0].id == 2); // threat 1 is gone, the others keep their ids
  CHECK(f.threats()[1].id == 3);
  CHECK(f.version() == 3);
  CHECK(f.pendingEvents() == 0);
  CHECK_THROWS_AS(f.update(8.0), std::invalid_argument); // time runs forwards only
}

TEST_CASE("threat picture: two events at the same time are one update", "[threat_picture]") {
  ThreatPicture f({{Vec2(0, 0), 10}}, {add(2.0, 2, Vec2(30, 0), 3), add(2.0, 3, Vec2(60, 0), 3)});
  CHECK(f.update(2.0));
  CHECK(f.threats().size() == 3);
  CHECK(f.version() == 3);
}

TEST_CASE("threat picture: a moving threat's centre is c0 + v (t - t0), piecewise", "[threat_picture]") {
  ThreatPicture f({{Vec2(0, 0), 10}}, {move(1.0, 1, Vec2(2, -1)), move(4.0, 1, Vec2(0, 3)), move(6.0, 1, Vec2::Zero())});
  f.update(0.5);
  CHECK(f.threats()[0].disc.center == Vec2(0, 0));
  CHECK_FALSE(f.moving());
  f.update(3.0); // 2 s at (2, -1)
  CHECK(f.moving());
  CHECK(f.threats()[0].disc.center.x() == Approx(4.0).margin(1e-12));
  CHECK(f.threats()[0].disc.center.y() == Approx(-2.0).margin(1e-12));
  f.update(5.5); // 3 s at (2, -1), then 1.5 s at (0, 3)
  CHECK(f.threats()[0].disc.center.x() == Approx(6.0).margin(1e-12));
  CHECK(f.threats()[0].disc.center.y() == Approx(-3.0 + 4.5).margin(1e-12));
  f.update(100.0); // stopped at t = 6: (6, -3 + 6)
  CHECK_FALSE(f.moving());
  CHECK(f.threats()[0].disc.center.x() == Approx(6.0).margin(1e-12));
  CHECK(f.threats()[0].disc.center.y() == Approx(3.0).margin(1e-12));
  CHECK(f.threats()[0].disc.radius == 10);
}

TEST_CASE("threat picture: the picture does not depend on the steps it is asked at", "[threat_picture][property]") {
  std::mt19937_64 rng(20261216);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<ThreatEvent> events;
    double t = 0.0;
    for (int k = 0; k < 6; ++k) {
      t += 0.5 + (u(rng) + 5.0) / 2.0;
      events.push_back(move(t, 1 + static_cast<std::uint32_t>(k % 2), Vec2(u(rng), u(rng))));
    }
    const std::vector<Threat> initial{{Vec2(u(rng), u(rng)), 5}, {Vec2(u(rng), u(rng)), 7}};
    ThreatPicture coarse(initial, events), fine(initial, events);
    const double end = t + 3.0;
    for (double s = 0.0; s <= end; s += 0.001) {
      fine.update(s);
    }
    fine.update(end);
    coarse.update(end);
    for (std::size_t i = 0; i < 2; ++i) {
      CHECK(fine.threats()[i].disc.center.x() == Approx(coarse.threats()[i].disc.center.x()).margin(1e-9));
      CHECK(fine.threats()[i].disc.center.y() == Approx(coarse.threats()[i].disc.center.y()).margin(1e-9));
    }
    CHECK(fine.version() == coarse.version());
  }
}

TEST_CASE("threat picture: events that name no threat are refused", "[threat_picture]") {
  CHECK_THROWS_AS(ThreatPicture({{Vec2(0, 0), 1}}, {remove(1.0, 2)}), std::invalid_argument);
  CHECK_THROWS_AS(ThreatPicture({{Vec2(0, 0), 1}}, {add(1.0, 3, Vec2(5, 5), 1)}), std::invalid_argument);
  CHECK_THROWS_AS(ThreatPicture({{Vec2(0, 0), 1}}, {remove(2.0, 1), move(1.0, 1, Vec2(1, 0))}), std::invalid_argument);
}
