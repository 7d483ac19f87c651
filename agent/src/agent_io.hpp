#pragma once
// The DDS of one agent process (AgentApp's glue): what all its UAVs share (the participant, the
// topics, the writers of commands and slot requests, the readers that only some comms modes read,
// the waitset) and the content filter of a UAV's neighbours' reader. No protocol: that is Pilot's.
#include "swarmnet/agent/agent_app.hpp"
#include "swarmnet/agent/pilot.hpp"
#include "swarmnet/dds.hpp"
#include "swarmnet/interest.hpp"
#include "swarmnet/qos.hpp"
#include "swarmnet/scenario.hpp"
#include "swarmnet/topics.hpp"

#include <atomic>
#include <chrono>
#include <random>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <utility>

namespace swarmnet::agent {

/// Waitset attachments of the agent's loop.
constexpr dds_attach_t kStop = 1;
constexpr dds_attach_t kData = 2;

/// A fresh random id of an agent (each UAV's) or of an agent process.
inline std::uint64_t newNonce() {
  std::random_device rd;
  std::uint64_t n = (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^
                    static_cast<std::uint64_t>(Clock::now().time_since_epoch().count());
  return n == 0 ? 1 : n;
}

struct PilotIo;

/// The content filter of a UAV's neighbour reader: lets through only the states that can matter
/// to it (interest::mayMatter around its newest own position), and every sample it cannot judge
/// (no own position yet, a non-finite field: the glue checks and drops those, with a warning).
/// Runs on Cyclone's receive thread, hence the atomics.
struct NearFilter {
  std::atomic<double> x{0.0}, y{0.0};
  std::atomic<bool> known{false};
  double radius = 0.0; ///< [m] interest::filterRadius
  void set(const Vec2& p) {
    x.store(p.x(), std::memory_order_relaxed);
    y.store(p.y(), std::memory_order_relaxed);
    known.store(true, std::memory_order_release);
  }
  static bool accept(const void* sample, void* arg) {
    const auto& m = *static_cast<const swarmnet_msg_UavState*>(sample);
    const auto& f = *static_cast<const NearFilter*>(arg);
    if (!f.known.load(std::memory_order_acquire) || m.phase != swarmnet_msg_AGENT_FLYING) {
      return true;
    }
    return interest::mayMatter(Vec2(f.x.load(std::memory_order_relaxed), f.y.load(std::memory_order_relaxed)),
                               Vec2(m.x, m.y), f.radius);
  }
};

/// What all the UAVs of this process share: the participant, the topics, the shared writers and
/// readers (mission, route, status, grants), the waitset.
struct Shared {
  Shared(const AgentOptions& opt, std::shared_ptr<spdlog::logger> l)
      : log(std::move(l)),
        lease(dds::leaseFromSeconds(opt.lease_s)),
        batched(opt.ids.size() > 1 && !opt.cells),
        pp(batched ? dds::withWriteBatch(opt.dds) : opt.dds),
        topics(pp, lease),
        w_cmd(pp, topics.command(), qos::commandWriter(lease)),
        w_req(pp, topics.slot_request(), qos::claimWriter(lease)),
        g_stop(pp),
        ws(pp),
        cells(opt.cells),
        filter(opt.filter),
        process_nonce(newNonce()),
        own(pp, dds::Qos().partition({interest::processPartition(process_nonce)})) {}
  /// Several UAVs in one partition: they share one state writer and one neighbours' reader, and
  /// the process's writes go out in batches (Cyclone's Internal/WriteBatch), flushed once a round:
  /// K states of a tick in one packet instead of K.
  std::shared_ptr<spdlog::logger> log;
  dds_duration_t lease;
  bool batched;
  dds::Participant pp;
  dds::SwarmTopics topics;
  dds::Writer<swarmnet_msg_SteeringCommand> w_cmd;
  dds::Writer<swarmnet_msg_SlotRequest> w_req;
  dds::GuardCondition g_stop;
  dds::WaitSet ws;
  bool cells;  ///< states in per-cell partitions (else all in one)
  bool filter; ///< neighbour states through a content filter around the UAV
  /// This process (one for all its UAVs): the world writes its slot grants and its UAVs' radio
  /// frames (comms radio) in the partition named after it, so no other process receives them.
  std::uint64_t process_nonce;
  dds::Subscriber own; ///< in this process's partition (interest::processPartition)
  /// How the mission says the UAVs hear each other; the readers follow it (setComms).
  std::optional<CommsMode> comms;
  DroppedSamples dropped{log};
  std::uint64_t frame_samples = 0; ///< radio frames taken
  std::uint64_t peer_samples = 0;  ///< neighbour states taken (all UAVs of the process)
  std::uint64_t world_samples = 0; ///< world states taken
  std::uint64_t status_samples = 0;
  /// The world's states of this process's UAVs: one reader, a content filter on the id range
  /// (Cyclone drops the others' states before they are stored: they wake nothing).
  struct IdRange {
    std::atomic<std::uint32_t> lo{0}, hi{UINT32_MAX};
    static bool accept(const void* sample, void* arg) {
      const auto& m = *static_cast<const swarmnet_msg_WorldUavState*>(sample);
      const auto& r = *static_cast<const IdRange*>(arg);
      return m.id >= r.lo.load(std::memory_order_relaxed) && m.id <= r.hi.load(std::memory_order_relaxed);
    }
  };
  IdRange world_ids;
  struct WorldIn {
    explicit WorldIn(Shared& s)
        : sub(s.pp, dds::Qos().partition({interest::kWorldPartition})),
          topic(filtered(s)),
          r(sub, topic, qos::state(s.lease)),
          c(r.get()) {}
    static dds::Topic<swarmnet_msg_WorldUavState> filtered(Shared& s) {
      dds::Topic<swarmnet_msg_WorldUavState> t(s.pp, qos::state(s.lease));
      t.setFilter(&IdRange::accept, &s.world_ids);
      return t;
    }
    dds::Subscriber sub;
    dds::Topic<swarmnet_msg_WorldUavState> topic;
    dds::Reader<swarmnet_msg_WorldUavState> r;
    dds::ReadCondition c;
  };
  std::unique_ptr<WorldIn> world; ///< comms direct only: the world's states of this process's UAVs
  /// The radio frames of this process's UAVs (comms radio): its own partition, no filter needed.
  /// No read condition: its samples are taken by a listener (AgentApp::Impl::on_frames).
  struct RadioIn {
    explicit RadioIn(Shared& s) : r(s.own, s.topics.radio_frame(), qos::state(s.lease)) {}
    dds::Reader<swarmnet_msg_RadioFrame> r;
  };
  std::unique_ptr<RadioIn> radio;
  /// The swarm status: comms direct only (the tick barrier reads each tick's active ids, and the
  /// end of the run). Under comms radio the frames say all an agent needs, so no status packet, nor
  /// its acknowledgement, costs an agent process anything.
  struct StatusIn {
    explicit StatusIn(Shared& s) : r(s.pp, s.topics.status(), qos::status()), c(r.get()) {}
    dds::Reader<swarmnet_msg_SwarmStatus> r;
    dds::ReadCondition c;
  };
  std::unique_ptr<StatusIn> status_in;
  /// Frames that came before their UAV's grant was taken (kept, as `unclaimed`, with their list).
  std::map<std::uint32_t, std::pair<WorldFix, std::vector<HeardTable::Heard>>> unclaimed_frames;
  /// The newest world state of each id not (yet) held here, with its info: the first state of a
  /// UAV can come before its grant.
  std::map<std::uint32_t, std::pair<swarmnet_msg_WorldUavState, dds_sample_info_t>> unclaimed;
  std::function<void(PilotIo&)> on_granted;
  void onGranted(PilotIo& p) {
    if (on_granted) {
      on_granted(p);
    }
  }
  /// batched: the state writer and neighbours' reader of all the UAVs of the process.
  /// `read` false (comms radio): the writer only; the states are for monitors, and with no reader
  /// of them in the agents no agent process receives them.
  struct SharedIo {
    SharedIo(Shared& s, bool read)
        : pub(s.pp, dds::Qos().partition({interest::kOnePartition})),
          w(pub, s.topics.uav_state(), qos::neighbourState()) {
      if (read) {
        sub.emplace(s.pp, dds::Qos().partition({interest::kOnePartition}));
        r.emplace(*sub, s.topics.uav_state(), qos::neighbourState());
        c.emplace(r->get());
      }
    }
    dds::Publisher pub;
    dds::Writer<swarmnet_msg_UavState> w;
    std::optional<dds::Subscriber> sub;
    std::optional<dds::Reader<swarmnet_msg_UavState>> r;
    std::optional<dds::ReadCondition> c;
  };
  std::unique_ptr<SharedIo> io;

  /// The mission's comms: direct reads the world's states and (batched) the neighbours' states;
  /// radio reads neither (the frames carry both). Changes only between runs.
  void setComms(CommsMode m) {
    if (comms == m) {
      return;
    }
    comms = m;
    const bool direct = m == CommsMode::Direct;
    if (io && io->c) {
      ws.detach(io->c->get());
    }
    io.reset();
    if (batched) {
      io = std::make_unique<SharedIo>(*this, direct);
      if (io->c) {
        ws.attach(io->c->get(), 2);
      }
    }
    follow(world, direct);
    follow(status_in, direct);
  }
  /// A reader that only some comms modes read: made and attached to the waitset when `wanted`,
  /// detached and gone when not.
  template <typename In>
  void follow(std::unique_ptr<In>& in, bool wanted) {
    if (wanted && !in) {
      in = std::make_unique<In>(*this);
      ws.attach(in->c.get(), 2);
    } else if (!wanted && in) {
      ws.detach(in->c.get());
      in.reset();
    }
  }
  /// Sends what the batch holds (batched only).
  void flush() {
    if (!batched) {
      return;
    }
    if (io) {
      io->w.flush();
    }
    w_cmd.flush();
    w_req.flush();
  }
};

} // namespace swarmnet::agent
