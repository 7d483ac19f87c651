#include "swarmnet/geometry.hpp"

#include <catch2/catch.hpp>

#include <random>

using swarmnet::Polyline;
using swarmnet::Vec2;

TEST_CASE("closest point and distance to a segment", "[geometry]") {
  const Vec2 a(0, 0), b(10, 0);
  double t = -1;
  CHECK(swarmnet::closestPointOnSegment(Vec2(3, 4), a, b, &t) == Vec2(3, 0));
  CHECK(t == Approx(0.3));
  CHECK(swarmnet::pointSegmentDistance(Vec2(3, 4), a, b) == Approx(4.0));
  CHECK(swarmnet::pointSegmentDistance(Vec2(-3, 4), a, b) == Approx(5.0)); // beyond the end: distance to a
  CHECK(swarmnet::pointSegmentDistance(Vec2(1, 1), a, a) == Approx(std::sqrt(2.0))); // degenerate segment
}

TEST_CASE("length of a segment inside a disc", "[geometry]") {
  // Chord through the centre of a radius-5 disc: 10 m; at distance 3 from the centre: 2*sqrt(25-9) = 8 m.
  CHECK(swarmnet::segmentLengthInsideDisc(Vec2(-10, 0), Vec2(10, 0), Vec2(0, 0), 5) == Approx(10.0));
  CHECK(swarmnet::segmentLengthInsideDisc(Vec2(-10, 3), Vec2(10, 3), Vec2(0, 0), 5) == Approx(8.0));
  // Segment ending at the centre: half the chord.
  CHECK(swarmnet::segmentLengthInsideDisc(Vec2(-10, 0), Vec2(0, 0), Vec2(0, 0), 5) == Approx(5.0));
  CHECK(swarmnet::segmentLengthInsideDisc(Vec2(-10, 6), Vec2(10, 6), Vec2(0, 0), 5) == 0.0);
  CHECK(swarmnet::segmentLengthInsideDisc(Vec2(1, 1), Vec2(1, 1), Vec2(0, 0), 5) == 0.0);
}

TEST_CASE("clampNorm and safeNormalized never make NaN", "[geometry]") {
  CHECK(swarmnet::clampNorm(Vec2(3, 4), 2.5) .isApprox(Vec2(1.5, 2.0)));
  CHECK(swarmnet::clampNorm(Vec2(3, 4), 10) == Vec2(3, 4));
  CHECK(swarmnet::clampNorm(Vec2::Zero(), 0) == Vec2::Zero());
  CHECK(swarmnet::safeNormalized(Vec2::Zero(), Vec2(1, 0)) == Vec2(1, 0));
  CHECK(swarmnet::safeNormalized(Vec2(0, 2), Vec2(1, 0)) == Vec2(0, 1));
}

TEST_CASE("polyline arc length, projection and point at", "[geometry]") {
  const Polyline p({Vec2(0, 0), Vec2(10, 0), Vec2(10, 10)});
  CHECK(p.length() == Approx(20.0));
  CHECK(p.pointAt(-1) == Vec2(0, 0));
  CHECK(p.pointAt(5).isApprox(Vec2(5, 0)));
  CHECK(p.pointAt(15).isApprox(Vec2(10, 5)));
  CHECK(p.pointAt(99) == Vec2(10, 10));
  const auto pr = p.project(Vec2(12, 4));
  CHECK(pr.segment == 1);
  CHECK(pr.s == Approx(14.0));
  CHECK(pr.distance == Approx(2.0));

  // Property: pointAt(project(q).s) is the projected point, for random q.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-20, 30);
  for (int i = 0; i < 200; ++i) {
    const Vec2 q(u(rng), u(rng));
    const auto r = p.project(q);
    CHECK((p.pointAt(r.s) - r.point).norm() < 1e-9);
    CHECK(r.distance <= (q - Vec2(0, 0)).norm() + 1e-12);
    CHECK(r.distance <= (q - Vec2(10, 10)).norm() + 1e-12);
  }
}
