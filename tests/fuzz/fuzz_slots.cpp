// libFuzzer target for the slot protocol's core: world::SlotAuthority driven the way the world's
// glue drives it (simworld/src/world_app.cpp), by any sequence of
//   - slot requests from a few agents (and now and then any nonce, 0 too), for any id, checked by
//     checkSlotRequest first as the glue does;
//   - the loss of an agent's liveliness (holderLost), the glue marking a flying UAV lost;
//   - the start of the run (held UAVs fly, the others are absent), ticks (grace periods run out),
//     and the tick boundary's joins (a reclaim or a late activation).
// After every step, what the protocol promises must hold, checked against a model of our own:
//   - no slot is held by two agents, no agent holds two slots; holder() and slotOf() agree;
//   - a grant is for an id in 1..N that was free (or the agent's own: a repeat), never for a
//     UAV lost past its grace period; a request for an id another live agent holds is refused with
//     SLOT_HELD; a refusal names no id and has a reason;
//   - the tenures (the report's `slots`): one open per held slot, for its holder; the tenures of
//     one UAV never overlap in time.
// Anything else (a crash, a sanitizer report, a broken promise) aborts.
//
// Built with clang only, by tests/fuzz/run_fuzz.sh (tests/fuzz/CMakeLists.txt).
// Reproduce a finding with: fuzz_slots CRASH_FILE
#include "swarmnet/convert.hpp"
#include "swarmnet/world/sim_world.hpp"
#include "swarmnet/world/slot_authority.hpp"

#include <fuzzer/FuzzedDataProvider.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

using namespace swarmnet;
using namespace swarmnet::world;

namespace {

void expect(bool ok, const char* what, const std::string& detail = "") {
  if (!ok) {
    std::fprintf(stderr, "fuzz_slots: promise broken: %s%s%s\n", what, detail.empty() ? "" : ": ", detail.c_str());
    std::abort();
  }
}

Scenario uavs(std::uint32_t n) {
  Scenario s;
  s.world.dt = 0.1;
  s.world.duration = 1000.0;
  s.target = Vec2(1e5, 0);
  for (std::uint32_t i = 0; i < n; ++i) {
    s.uavs.push_back(Vec2(0.0, 100.0 * i)); // far apart: no hazards
  }
  return s;
}

struct Model {
  std::map<std::uint64_t, std::uint32_t> held; ///< nonce -> id, from the decisions alone
};

void checkState(const SlotAuthority& slots, const SimWorld& sim, const Model& model, double now) {
  const std::uint32_t n = sim.uavCount();
  std::vector<int> open(n, 0);
  std::vector<double> last_end(n, -1.0);
  for (const auto& t : slots.tenures()) {
    expect(t.id >= 1 && t.id <= n, "tenure id in 1..N");
    expect(t.granted_s <= now, "tenure granted in the past");
    expect(t.granted_s >= last_end[t.id - 1], "tenures of one UAV do not overlap", std::to_string(t.id));
    expect(open[t.id - 1] == 0, "a tenure opens only after the last one of its UAV closed", std::to_string(t.id));
    if (t.released_s < 0.0) {
      ++open[t.id - 1];
      expect(slots.holder(t.id) == t.agent_nonce, "the open tenure is the holder's", std::to_string(t.id));
    } else {
      expect(t.released_s >= t.granted_s, "released after granted");
      last_end[t.id - 1] = t.released_s;
    }
  }
  std::size_t held = 0;
  for (std::uint32_t id = 1; id <= n; ++id) {
    const std::uint64_t h = slots.holder(id);
    expect((h != 0) == (open[id - 1] == 1), "a held slot has its one open tenure", std::to_string(id));
    if (h != 0) {
      ++held;
      const auto s = slots.slotOf(h);
      expect(s && *s == id, "holder() and slotOf() agree", std::to_string(id));
      const auto m = model.held.find(h);
      expect(m != model.held.end() && m->second == id, "the authority holds what its decisions said", std::to_string(id));
    }
  }
  expect(held == model.held.size(), "as many slots held as the decisions granted and losses freed");
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const std::uint32_t n = in.ConsumeIntegralInRange<std::uint32_t>(1, 6);
  const Scenario scenario = uavs(n);
  SimWorld sim(scenario);
  sim.setGracePeriod(in.ConsumeIntegralInRange<int>(0, 5) * 0.1);
  SlotAuthority slots(sim);
  Model model;
  double now = 0.0;
  std::size_t ops = 0;
  while (in.remaining_bytes() > 0 && ++ops < 400) {
    now += in.ConsumeIntegralInRange<int>(0, 3) * 0.25; // several events can share an instant
    switch (in.ConsumeIntegralInRange<int>(0, 5)) {
      case 0:
      case 1: { // a request
        swarmnet_msg_SlotRequest m{};
        m.agent_nonce = in.ConsumeIntegralInRange<int>(0, 15) == 0 ? in.ConsumeIntegral<std::uint64_t>()
                                                                   : in.ConsumeIntegralInRange<std::uint64_t>(1, 8);
        m.requested_id = in.ConsumeBool() ? in.ConsumeIntegralInRange<std::uint32_t>(0, n + 1) : in.ConsumeIntegral<std::uint32_t>();
        std::string why;
        if (!checkSlotRequest(m, &why)) {
          expect(m.agent_nonce == 0 && !why.empty(), "only nonce 0 is dropped, with a reason");
          break;
        }
        const auto before = model.held.find(m.agent_nonce);
        const bool held_before = before != model.held.end();
        const std::uint32_t want = m.requested_id;
        const std::uint64_t other = want >= 1 && want <= n ? slots.holder(want) : 0;
        const auto d = slots.request(SlotAuthority::Request{m.agent_nonce, want, 0}, now);
        expect(d.nonce == m.agent_nonce, "the decision answers the request");
        if (held_before) {
          expect(d.granted && d.repeat && d.id == before->second, "a holder gets its own slot again, whatever it asks");
          break;
        }
        if (!d.granted) {
          expect(d.id == 0 && d.refusal != SlotAuthority::Refusal::None && !d.reason.empty(), "a refusal names no id, says why");
          if (other != 0) {
            expect(d.refusal == SlotAuthority::Refusal::Held, "an id held by another live agent is refused as held");
          }
          break;
        }
        expect(!d.repeat, "a new grant is no repeat");
        expect(d.id >= 1 && d.id <= n, "a grant's id is in 1..N", std::to_string(d.id));
        expect(want == 0 || d.id == want, "a grant is for the id asked for (or any, for 0)");
        expect(other == 0 || want == 0, "never a slot another agent holds");
        if (slots.running()) {
          const auto st = sim.status(d.id);
          expect(st == UavStatus::Waiting || st == UavStatus::Absent || sim.reclaimable(d.id),
                 "once running, only a never-flown or reclaimable UAV is granted", std::to_string(d.id));
        }
        for (const auto& [nonce, id] : model.held) {
          expect(id != d.id, "the granted slot was free", std::to_string(d.id));
        }
        model.held[m.agent_nonce] = d.id;
        break;
      }
      case 2: { // an agent's liveliness lost
        const std::uint64_t nonce = in.ConsumeIntegralInRange<std::uint64_t>(1, 8);
        const auto l = slots.holderLost(nonce, now);
        const auto it = model.held.find(nonce);
        expect(l.has_value() == (it != model.held.end()), "a loss frees a slot exactly when the agent held one");
        if (l) {
          expect(l->id == it->second, "the loss frees the agent's own slot");
          expect(slots.holder(l->id) == 0, "the freed slot is free");
          model.held.erase(it);
          if (l->was_flying) {
            sim.markLost(l->id);
          }
        }
        break;
      }
      case 3: // the start: held UAVs fly, the others are absent (the glue's rule)
        if (!slots.running()) {
          for (std::uint32_t id = 1; id <= n; ++id) {
            if (slots.holder(id) != 0) {
              sim.activate(id);
            } else {
              sim.markAbsent(id);
            }
          }
          slots.setRunning(true);
        }
        break;
      case 4: // ticks: grace periods run out
        if (slots.running()) {
          for (int k = in.ConsumeIntegralInRange<int>(1, 4); k > 0; --k) {
            sim.step();
          }
        }
        break;
      default: // a tick boundary: the joins take effect
        for (const std::uint32_t id : slots.takeJoins()) {
          expect(slots.holder(id) != 0, "a join is for a held slot", std::to_string(id));
          if (!sim.reclaim(id) && (sim.status(id) == UavStatus::Waiting || sim.status(id) == UavStatus::Absent)) {
            sim.activate(id);
          }
        }
        break;
    }
    checkState(slots, sim, model, now);
  }
  return 0;
}
