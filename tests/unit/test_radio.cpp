// world::Radio: who hears whom, against brute-force recomputations and hand-computed values.
#include "swarmnet/world/radio.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>
#include <vector>

using swarmnet::RadioModel;
using swarmnet::RadioParams;
using swarmnet::Vec2;
using swarmnet::world::Radio;

namespace {

using Fixes = std::vector<Radio::Fix>;

/// `n` UAVs with ids first..first + n - 1, uniform in [0, side]^2, velocities in [-5, 5]^2 m/s.
Fixes randomFixes(std::mt19937_64& rng, std::size_t n, double side, std::uint32_t first = 1) {
  std::uniform_real_distribution<double> pos(0.0, side);
  std::uniform_real_distribution<double> vel(-5.0, 5.0);
  Fixes out;
  for (std::size_t i = 0; i < n; ++i) {
    Radio::Fix f;
    f.id = first + static_cast<std::uint32_t>(i);
    f.position = Vec2(pos(rng), pos(rng));
    f.velocity = Vec2(vel(rng), vel(rng));
    out.push_back(f);
  }
  return out;
}

/// Every fix moved by its velocity over `dt` [s].
void advance(Fixes& fixes, double dt) {
  for (auto& f : fixes) {
    f.position += f.velocity * dt;
  }
}

std::map<std::uint32_t, Radio::Fix> byId(const Fixes& fixes) {
  std::map<std::uint32_t, Radio::Fix> out;
  for (const auto& f : fixes) {
    out[f.id] = f;
  }
  return out;
}

/// O(N^2): the ids within `range` (inclusive) of `receiver` among `from`, ascending, not itself.
std::vector<std::uint32_t> idsWithin(const Fixes& from, const Radio::Fix& receiver, double range) {
  std::vector<std::uint32_t> out;
  for (const auto& f : from) {
    if (f.id != receiver.id && (f.position - receiver.position).norm() <= range) {
      out.push_back(f.id);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::uint32_t> idsOf(const std::vector<Radio::Heard>& heard) {
  std::vector<std::uint32_t> out;
  for (const auto& h : heard) {
    out.push_back(h.id);
  }
  return out;
}

bool strictlyAscending(const std::vector<Radio::Heard>& heard) {
  for (std::size_t i = 1; i < heard.size(); ++i) {
    if (!(heard[i - 1].id < heard[i].id)) {
      return false;
    }
  }
  return true;
}

bool hears(const Radio& radio, std::uint32_t receiver, std::uint32_t sender) {
  for (const auto& h : radio.heard(receiver)) {
    if (h.id == sender) {
      return true;
    }
  }
  return false;
}

RadioParams disc(double range, double loss, std::uint32_t latency = 0, std::uint64_t seed = 1) {
  RadioParams p;
  p.model = RadioModel::Disc;
  p.range = range;
  p.loss = loss;
  p.latency_ticks = latency;
  p.seed = seed;
  return p;
}

RadioParams logDistance(double range, double n, double sigma, double loss = 0.0, std::uint32_t latency = 0) {
  RadioParams p;
  p.model = RadioModel::LogDistance;
  p.range = range;
  p.path_loss_exponent = n;
  p.shadowing_db = sigma;
  p.loss = loss;
  p.latency_ticks = latency;
  return p;
}

/// Every list of every id 1..n of two radios equal, field by field.
void requireSameHeard(const Radio& a, const Radio& b, std::uint32_t n) {
  for (std::uint32_t id = 1; id <= n; ++id) {
    const auto& ha = a.heard(id);
    const auto& hb = b.heard(id);
    REQUIRE(ha.size() == hb.size());
    for (std::size_t i = 0; i < ha.size(); ++i) {
      REQUIRE(ha[i].id == hb[i].id);
      REQUIRE(ha[i].tick == hb[i].tick);
      REQUIRE(ha[i].position == hb[i].position);
      REQUIRE(ha[i].velocity == hb[i].velocity);
      REQUIRE(ha[i].obstacle == hb[i].obstacle);
    }
  }
}

} // namespace

TEST_CASE("radio: the perfect radio hears exactly the transmitters within reach, at once", "[radio]") {
  constexpr double kReach = 30.0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    std::mt19937_64 rng(seed);
    Radio radio(RadioParams{}, kReach);
    CHECK(radio.maxRange() == kReach);
    std::uint64_t links = 0;
    for (std::uint64_t tick = 10; tick < 13; ++tick) {
      Fixes fixes = randomFixes(rng, 200, 300.0); // about 6 neighbours each within 30 m
      // A few ids do not transmit this tick: they are neither heard nor hear.
      const auto silent = [&](const Radio::Fix& f) { return f.id % 17 == tick % 17; };
      fixes.erase(std::remove_if(fixes.begin(), fixes.end(), silent), fixes.end());
      radio.update(tick, fixes);
      const auto fix = byId(fixes);
      for (const auto& r : fixes) {
        const auto& heard = radio.heard(r.id);
        REQUIRE(idsOf(heard) == idsWithin(fixes, r, kReach));
        CHECK(strictlyAscending(heard));
        links += heard.size();
        for (const auto& h : heard) {
          CHECK(h.id != r.id);
          CHECK(h.tick == tick);
          CHECK_FALSE(h.obstacle);
          CHECK(h.position == fix.at(h.id).position); // bit-equal: the fix itself
          CHECK(h.velocity == fix.at(h.id).velocity);
        }
      }
      CHECK(radio.heard(static_cast<std::uint32_t>(17 + tick % 17)).empty()); // did not transmit
      CHECK(radio.heard(0).empty());
      CHECK(radio.heard(100000).empty());
    }
    CHECK(links > 1000); // the test tests something
    CHECK(radio.stats().offered == links);
    CHECK(radio.stats().heard == links);
    CHECK(radio.stats().lost == 0);
    CHECK(radio.stats().late_dropped == 0);
    CHECK(radio.stats().lossRate() == 0.0);
  }
}

TEST_CASE("radio: with no loss, a hears b iff b hears a (disc and perfect)", "[radio]") {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    std::mt19937_64 rng(100 + seed);
    const Fixes fixes = randomFixes(rng, 150, 200.0);
    Radio d(disc(25.0, 0.0), 30.0);
    Radio p(RadioParams{}, 30.0);
    d.update(1, fixes);
    p.update(1, fixes);
    std::size_t pairs = 0;
    for (const auto& a : fixes) {
      // The disc hears within its range (not the reach): the brute force says who.
      REQUIRE(idsOf(d.heard(a.id)) == idsWithin(fixes, a, 25.0));
      for (const auto& h : d.heard(a.id)) {
        CHECK(hears(d, h.id, a.id));
        ++pairs;
      }
      for (const auto& h : p.heard(a.id)) {
        CHECK(hears(p, h.id, a.id));
      }
    }
    CHECK(pairs > 300);
    CHECK(d.stats().lost == 0);
  }
}

TEST_CASE("radio: the range and the reach are inclusive: d <= range is heard, the next double is not", "[radio]") {
  const double beyond = std::nextafter(20.0, 100.0);
  const Fixes fixes = {{1, Vec2(0, 0), Vec2(0, 0)}, {2, Vec2(20, 0), Vec2(0, 0)}, {3, Vec2(0, -beyond), Vec2(0, 0)}};
  Radio d(disc(20.0, 0.0), 5.0);
  d.update(1, fixes);
  CHECK(idsOf(d.heard(1)) == std::vector<std::uint32_t>{2});
  Radio p(RadioParams{}, 20.0);
  p.update(1, fixes);
  CHECK(idsOf(p.heard(1)) == std::vector<std::uint32_t>{2});
  // Obstacles: within `reach`, inclusive, whatever the radio's range.
  Radio o(disc(100.0, 0.0), 20.0);
  o.update(1, {fixes[0]}, {fixes[1], fixes[2]});
  CHECK(idsOf(o.heard(1)) == std::vector<std::uint32_t>{2});
}

TEST_CASE("radio: the same ticks give the same decisions, whatever the order of the fixes", "[radio]") {
  const RadioParams params = logDistance(25.0, 2.7, 6.0, 0.2, 2);
  Radio a(params, 30.0);
  Radio b(params, 30.0);
  Radio shuffled(params, 30.0);
  RadioParams other_seed = params;
  other_seed.seed = 2;
  Radio c(other_seed, 30.0);
  std::mt19937_64 rng(7);
  Fixes fixes = randomFixes(rng, 100, 200.0);
  Fixes silent = randomFixes(rng, 10, 200.0, 101);
  std::size_t differs = 0;
  for (std::uint64_t tick = 0; tick < 20; ++tick) {
    advance(fixes, 0.5);
    a.update(tick, fixes, silent);
    b.update(tick, fixes, silent);
    Fixes f2 = fixes;
    Fixes s2 = silent;
    std::shuffle(f2.begin(), f2.end(), rng);
    std::shuffle(s2.begin(), s2.end(), rng);
    shuffled.update(tick, f2, s2);
    c.update(tick, fixes, silent);
    requireSameHeard(a, b, 110);
    requireSameHeard(a, shuffled, 110);
    for (std::uint32_t id = 1; id <= 100; ++id) {
      differs += idsOf(a.heard(id)) != idsOf(c.heard(id)) ? 1 : 0;
    }
  }
  for (const Radio* r : {&b, &shuffled}) {
    CHECK(r->stats().offered == a.stats().offered);
    CHECK(r->stats().lost == a.stats().lost);
    CHECK(r->stats().heard == a.stats().heard);
    CHECK(r->stats().late_dropped == a.stats().late_dropped);
    CHECK(r->stats().obstacles == a.stats().obstacles);
  }
  CHECK(a.stats().heard > 1000);
  CHECK(a.stats().obstacles > 0);
  CHECK(differs > 100); // the seed matters
}

TEST_CASE("radio: draw is a fixed hash, uniform on 0 <= u < 1, its own per direction", "[radio]") {
  // Pinned: the same on every platform (computed independently from splitmix64's definition).
  CHECK(Radio::draw(1, 2, 3, 4) == 0.9564099868318626);
  CHECK(Radio::draw(1, 2, 4, 3) == 0.4698137540831322);
  CHECK(Radio::draw(42, 1000000, 7, 9) == 0.24973543378760144);
  constexpr int kN = 200000;
  double sum = 0.0;
  double lo = 1.0, hi = 0.0;
  for (int i = 0; i < kN; ++i) {
    const double u = Radio::draw(3, static_cast<std::uint64_t>(i / 400), static_cast<std::uint32_t>(i % 20 + 1),
                                 static_cast<std::uint32_t>(i / 20 % 20 + 1));
    sum += u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  CHECK(lo >= 0.0);
  CHECK(hi < 1.0);
  CHECK(std::abs(sum / kN - 0.5) < 4.5 * std::sqrt(1.0 / 12.0 / kN));
}

TEST_CASE("radio: the disc loses links at the rate `loss`, and the stats count what the lists hold", "[radio]") {
  for (const double p : {0.1, 0.3, 0.5}) {
    Radio radio(disc(100.0, p, 0, 11), 30.0);
    std::mt19937_64 rng(5);
    const Fixes fixes = randomFixes(rng, 50, 10.0); // a tight cluster: every pair within range
    std::uint64_t heard = 0;
    for (std::uint64_t tick = 1; tick <= 200; ++tick) {
      radio.update(tick, fixes);
      for (const auto& f : fixes) {
        heard += radio.heard(f.id).size();
      }
    }
    const auto& s = radio.stats();
    const double n = 50.0 * 49.0 * 200.0;
    REQUIRE(s.offered == static_cast<std::uint64_t>(n));
    CHECK(s.offered - s.lost == heard);
    CHECK(s.heard == heard);
    CHECK(std::abs(s.lossRate() - p) < 4.5 * std::sqrt(p * (1.0 - p) / n));
  }
}

TEST_CASE("radio: a state is heard exactly latency_ticks late, with the sender's fix of then", "[radio]") {
  for (const std::uint32_t latency : {0u, 1u, 3u}) {
    CAPTURE(latency);
    constexpr double kRange = 40.0;
    Radio radio(disc(kRange, 0.0, latency), 30.0);
    Radio lossy(disc(kRange, 0.3, latency), 30.0);
    std::mt19937_64 rng(21);
    Fixes fixes = randomFixes(rng, 30, 120.0);
    for (auto& f : fixes) {
      f.velocity *= 4.0; // up to 20 m/s: the neighbourhoods change from tick to tick
    }
    std::map<std::uint64_t, Fixes> sent; // tick -> the fixes of then
    constexpr std::uint64_t kFirst = 5;
    std::size_t checked = 0;
    for (std::uint64_t tick = kFirst; tick < kFirst + 25; ++tick) {
      advance(fixes, 0.5);
      sent[tick] = fixes;
      radio.update(tick, fixes);
      lossy.update(tick, fixes);
      for (const auto& r : fixes) {
        if (tick < kFirst + latency) {
          CHECK(radio.heard(r.id).empty());
          CHECK(lossy.heard(r.id).empty());
          continue;
        }
        // Without loss: exactly the senders within range of the receiver at the tick sent.
        const Fixes& then = sent.at(tick - latency);
        const auto r_then = byId(then).at(r.id);
        REQUIRE(idsOf(radio.heard(r.id)) == idsWithin(then, r_then, kRange));
        const auto fix = byId(then);
        for (const Radio* x : {&radio, &lossy}) {
          for (const auto& h : x->heard(r.id)) {
            CHECK(h.tick == tick - latency);
            CHECK(h.position == fix.at(h.id).position);
            CHECK(h.velocity == fix.at(h.id).velocity);
            ++checked;
          }
        }
      }
    }
    CHECK(checked > 500);
    // What is still in the air is neither heard nor lost nor dropped yet.
    const auto& s = lossy.stats();
    CHECK(s.lost > 0);
    CHECK(s.late_dropped == 0);
    CHECK(s.offered >= s.lost + s.heard);
  }
}

TEST_CASE("radio: log-distance arrival probability: Q(10 n log10(d / range) / sigma)", "[radio]") {
  const Radio radio(logDistance(30.0, 2.0, 4.0), 30.0);
  CHECK(radio.arrivalProbability(30.0) == 0.5); // Q(0), exactly
  CHECK(radio.arrivalProbability(0.0) == 1.0);
  CHECK(radio.arrivalProbability(1e-9) == Approx(1.0).margin(1e-12));
  // Hand-computed: Q(20 log10(2) / 4) = Q(1.50515) = 0.0661428.
  CHECK(radio.arrivalProbability(60.0) == Approx(0.0661428).margin(1e-6));
  // And at half the range, by symmetry of Q: 1 - 0.0661428.
  CHECK(radio.arrivalProbability(15.0) == Approx(1.0 - 0.0661428).margin(1e-6));
  // The last distance tried: where P = 1e-3, 30 * 10^(3.0902 * 4 / 20) = 124.4977 m.
  CHECK(radio.maxRange() == Approx(124.49768).margin(1e-4));
  CHECK(radio.arrivalProbability(radio.maxRange()) == Approx(1e-3).epsilon(1e-3));
  CHECK(radio.arrivalProbability(radio.maxRange() * 1.0001) == 0.0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> dist(0.0, 130.0);
  std::vector<double> ds;
  for (int i = 0; i < 2000; ++i) {
    ds.push_back(dist(rng));
  }
  std::sort(ds.begin(), ds.end());
  for (std::size_t i = 1; i < ds.size(); ++i) {
    REQUIRE(radio.arrivalProbability(ds[i]) <= radio.arrivalProbability(ds[i - 1]));
    REQUIRE(radio.arrivalProbability(ds[i]) >= 0.0);
  }
  // Disc and perfect: within range or not (inclusive).
  const Radio d(disc(20.0, 0.5), 30.0);
  CHECK(d.maxRange() == 20.0);
  CHECK(d.arrivalProbability(20.0) == 1.0);
  CHECK(d.arrivalProbability(std::nextafter(20.0, 100.0)) == 0.0);
  const Radio p(RadioParams{}, 30.0);
  CHECK(p.arrivalProbability(30.0) == 1.0);
  CHECK(p.arrivalProbability(31.0) == 0.0);
}

TEST_CASE("radio: nothing is heard beyond the range, near it, links arrive at the model's rate", "[radio]") {
  for (const double loss : {0.0, 0.3}) {
    CAPTURE(loss);
    constexpr double kRange = 20.0;
    Radio radio(logDistance(kRange, 3.0, 6.0, loss), 30.0);
    REQUIRE(radio.maxRange() == Approx(82.998453).margin(1e-4)); // 20 * 10^(3.0902 * 6 / 30)
    Radio d(disc(kRange, 0.0), 30.0);
    std::mt19937_64 rng(9);
    double expected = 0.0, variance = 0.0, arrived = 0.0;
    std::size_t beyond_range = 0, in_bin = 0;
    for (std::uint64_t tick = 0; tick < 30; ++tick) {
      const Fixes fixes = randomFixes(rng, 150, 250.0);
      radio.update(tick, fixes);
      d.update(tick, fixes);
      const auto fix = byId(fixes);
      for (const auto& r : fixes) {
        for (const auto& h : radio.heard(r.id)) {
          const double dist = (fix.at(h.id).position - r.position).norm();
          REQUIRE(dist <= radio.maxRange());
          beyond_range += dist > kRange ? 1 : 0;
        }
        for (const auto& h : d.heard(r.id)) {
          REQUIRE((fix.at(h.id).position - r.position).norm() <= kRange);
        }
        // Every link with d in [0.8, 1.25] range: heard or not, against P(d) (1 - loss).
        for (const auto& s : fixes) {
          const double dist = (s.position - r.position).norm();
          if (s.id == r.id || dist < 0.8 * kRange || dist > 1.25 * kRange) {
            continue;
          }
          const double prob = radio.arrivalProbability(dist) * (1.0 - loss);
          expected += prob;
          variance += prob * (1.0 - prob);
          arrived += hears(radio, r.id, s.id) ? 1.0 : 0.0;
          ++in_bin;
        }
      }
    }
    CHECK(beyond_range > 100); // the shadowing carries some links beyond `range`
    REQUIRE(in_bin > 2000);
    CHECK(std::abs(arrived - expected) < 4.5 * std::sqrt(variance));
  }
}

TEST_CASE("radio: obstacles are sensed within reach, at once, never lost, once per id", "[radio]") {
  constexpr double kReach = 30.0;
  Radio radio(disc(50.0, 0.9, 3), kReach);
  std::mt19937_64 rng(13);
  Fixes fixes = randomFixes(rng, 20, 100.0);
  const Fixes silent = randomFixes(rng, 10, 100.0, 21);
  std::uint64_t sightings = 0;
  for (std::uint64_t tick = 1; tick <= 10; ++tick) {
    advance(fixes, 0.5);
    radio.update(tick, fixes, silent);
    for (const auto& r : fixes) {
      const auto& heard = radio.heard(r.id);
      CHECK(strictlyAscending(heard)); // an id once only
      std::vector<std::uint32_t> sensed;
      for (const auto& h : heard) {
        if (h.obstacle) {
          sensed.push_back(h.id);
          CHECK(h.tick == tick);
          CHECK(h.position == silent[h.id - 21].position);
          CHECK(h.velocity == silent[h.id - 21].velocity);
        } else {
          CHECK(h.id <= 20);
        }
      }
      CHECK(sensed == idsWithin(silent, r, kReach)); // all within reach, none beyond
      sightings += sensed.size();
    }
    for (const auto& o : silent) {
      CHECK(radio.heard(o.id).empty()); // an obstacle hears nothing
    }
  }
  CHECK(sightings > 50);
  CHECK(radio.stats().obstacles == sightings);
}

TEST_CASE("radio: a UAV that falls silent is sensed as an obstacle, not also heard from the air", "[radio]") {
  Radio radio(disc(50.0, 0.0, 3), 30.0);
  Radio::Fix a{1, Vec2(0, 0), Vec2(1, 0)};
  Radio::Fix b{2, Vec2(5, 0), Vec2(0, 1)};
  for (std::uint64_t tick = 1; tick <= 3; ++tick) {
    radio.update(tick, {a, b});
  }
  // From tick 4, UAV 2 sends nothing: its states of ticks 1..3 are still in the air, due at 4..6.
  for (std::uint64_t tick = 4; tick <= 7; ++tick) {
    b.position += Vec2(0, 0.5);
    radio.update(tick, {a}, {b});
    const auto& heard = radio.heard(1);
    REQUIRE(heard.size() == 1);
    CHECK(heard[0].id == 2);
    CHECK(heard[0].obstacle);
    CHECK(heard[0].tick == tick);
    CHECK(heard[0].position == b.position);
    CHECK(radio.heard(2).empty());
  }
  CHECK(radio.stats().obstacles == 4);
}

TEST_CASE("radio: a receiver that stops flying drops what is due to it, what it sent still arrives", "[radio]") {
  Radio radio(disc(50.0, 0.0, 2), 30.0);
  const Fixes all = {{1, Vec2(0, 0), Vec2(1, 0)}, {2, Vec2(10, 0), Vec2(0, 1)}, {3, Vec2(0, 10), Vec2(-1, 0)}};
  const Fixes two = {all[0], all[1]};
  for (std::uint64_t tick = 1; tick <= 3; ++tick) {
    radio.update(tick, all); // 6 links a tick
  }
  CHECK(radio.stats().heard == 6); // those of tick 1, at tick 3
  radio.update(4, two);           // due: those of tick 2; UAV 3 is gone
  CHECK(radio.heard(3).empty());
  CHECK(radio.stats().late_dropped == 2); // 1 -> 3 and 2 -> 3
  CHECK(idsOf(radio.heard(1)) == std::vector<std::uint32_t>{2, 3}); // 3's state of tick 2 was in the air
  CHECK(radio.heard(1)[1].tick == 2);
  radio.update(5, two); // those of tick 3
  CHECK(radio.stats().late_dropped == 4);
  CHECK(idsOf(radio.heard(2)) == std::vector<std::uint32_t>{1, 3});
  radio.update(6, two); // those of tick 4: UAV 3 sent nothing
  CHECK(idsOf(radio.heard(1)) == std::vector<std::uint32_t>{2});
  CHECK(radio.stats().late_dropped == 4);
  // A tick not run: its due states are dropped (no receiver flew then). Ticks 5 and 6 sent 2 each.
  radio.update(9, two);
  CHECK(radio.stats().late_dropped == 8);
  CHECK(radio.heard(1).empty());
  const auto& s = radio.stats();
  CHECK(s.offered == s.lost + s.heard + s.late_dropped + 2); // the 2 links of tick 9 are in the air
}

TEST_CASE("radio: bad arguments are refused", "[radio]") {
  CHECK_THROWS_AS(Radio(RadioParams{}, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(Radio(RadioParams{}, -1.0), std::invalid_argument);
  CHECK_THROWS_AS(Radio(RadioParams{}, std::numeric_limits<double>::infinity()), std::invalid_argument);
  CHECK_THROWS_AS(Radio(RadioParams{}, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  CHECK_THROWS_AS(Radio(disc(0.0, 0.0), 30.0), std::invalid_argument);
  Radio radio(RadioParams{}, 30.0);
  const Fixes one = {{1, Vec2(0, 0), Vec2(0, 0)}, {2, Vec2(1, 0), Vec2(0, 0)}};
  radio.update(3, one);
  CHECK_THROWS_AS(radio.update(3, one), std::invalid_argument); // ticks increase
  CHECK_THROWS_AS(radio.update(4, {{0, Vec2(0, 0), Vec2(0, 0)}}), std::invalid_argument);
  CHECK_THROWS_AS(radio.update(4, {one[0], one[0]}), std::invalid_argument);
  // A refused update leaves the last tick's lists as they were.
  CHECK(idsOf(radio.heard(1)) == std::vector<std::uint32_t>{2});
  // An id in both lists is a transmitter.
  radio.update(4, one, {one[1]});
  REQUIRE(radio.heard(1).size() == 1);
  CHECK_FALSE(radio.heard(1)[0].obstacle);
  CHECK(idsOf(radio.heard(2)) == std::vector<std::uint32_t>{1});
}

TEST_CASE("radio: the perfect radio's relevance: within it all, beyond it only whom each receiver needs", "[radio]") {
  constexpr double kWithin = 15.0, kReach = 45.0;
  std::mt19937_64 rng(77);
  Radio radio(RadioParams{}, kReach);
  // A receiver needs a sender beyond kWithin when the sender closes on it (a direction of its own).
  const auto closing = [](const Radio::Fix& rx, const Radio::Fix& tx) {
    return (tx.position - rx.position).dot(tx.velocity - rx.velocity) < 0.0;
  };
  radio.setRelevance(kWithin, closing);
  std::uint64_t far_links = 0, near_links = 0;
  for (std::uint64_t tick = 1; tick <= 3; ++tick) {
    const Fixes fixes = randomFixes(rng, 200, 300.0);
    radio.update(tick, fixes);
    for (const auto& r : fixes) {
      std::vector<std::uint32_t> want;
      for (const auto& t : fixes) {
        const double d = (t.position - r.position).norm();
        if (t.id != r.id && d <= kReach && (d <= kWithin || closing(r, t))) {
          want.push_back(t.id);
          (d <= kWithin ? near_links : far_links) += 1;
        }
      }
      std::sort(want.begin(), want.end());
      REQUIRE(idsOf(radio.heard(r.id)) == want);
    }
  }
  CHECK(near_links > 100);
  CHECK(far_links > 100);
  CHECK(radio.stats().offered == radio.stats().heard); // a link left out is not tried, so not lost
  RadioParams disc;
  disc.model = RadioModel::Disc;
  disc.range = 30.0;
  Radio other(disc, kWithin);
  CHECK_THROWS_AS(other.setRelevance(kWithin, closing), std::invalid_argument);
}

TEST_CASE("radio: the relevance's reach bound searches less and hears the same, a bound too short hears less", "[radio]") {
  constexpr double kWithin = 15.0, kReach = 45.0, kRate = 0.5; // [m] [m] [1/s]
  // Needed beyond kWithin only when closing at w > kRate (d - kWithin): so never beyond
  // kWithin + w / kRate, and w <= |v_rx - v_tx| <= the velocity box's diagonal.
  const auto needs = [](const Radio::Fix& rx, const Radio::Fix& tx) {
    const Vec2 dp = tx.position - rx.position;
    const double d = dp.norm();
    const double w = -dp.dot(tx.velocity - rx.velocity) / d;
    return w > kRate * (d - kWithin);
  };
  const auto bound = [](double spread) { return kWithin + spread / kRate; };
  const auto too_short = [](double spread) { return kWithin + 0.25 * spread / kRate; };
  std::mt19937_64 rng(78);
  std::uniform_real_distribution<double> jitter(-1.0, 1.0);
  Radio all(RadioParams{}, kReach), bounded(RadioParams{}, kReach), short_sighted(RadioParams{}, kReach);
  all.setRelevance(kWithin, needs);
  bounded.setRelevance(kWithin, needs, bound);
  short_sighted.setRelevance(kWithin, needs, too_short);
  std::uint64_t far = 0, missed = 0;
  for (std::uint64_t tick = 1; tick <= 40; ++tick) {
    // A swarm flying together (spread about 2 m/s: searched to about 19 m), every fourth tick one
    // that does not (random velocities: searched to the full 45 m).
    Fixes fixes = randomFixes(rng, 300, 200.0);
    if (tick % 4 != 0) {
      for (auto& f : fixes) {
        f.velocity = Vec2(12.0, -3.0) + Vec2(jitter(rng), jitter(rng)) * (tick % 2 == 0 ? 0.7 : 6.0);
      }
    }
    all.update(tick, fixes);
    bounded.update(tick, fixes);
    short_sighted.update(tick, fixes);
    for (const auto& r : fixes) {
      REQUIRE(idsOf(bounded.heard(r.id)) == idsOf(all.heard(r.id)));
      for (const auto& h : all.heard(r.id)) {
        far += (h.position - r.position).norm() > kWithin ? 1 : 0;
      }
      missed += all.heard(r.id).size() - short_sighted.heard(r.id).size();
    }
  }
  CHECK(far > 200);    // the far links are there to be kept
  CHECK(missed > 10);  // and a bound that lies loses some: the bound is what limits the search
  CHECK(bounded.stats().offered == all.stats().offered);
}
