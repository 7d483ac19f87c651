#include "swarmnet/agent/agent_app.hpp"

#include "agent_io.hpp"
#include "pilot_wire.hpp"
#include "swarmnet/agent/crew.hpp"
#include "swarmnet/agent/pilot.hpp"
#include "swarmnet/convert.hpp"

#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace swarmnet::agent {

/// One UAV of the process: the pilot (its protocol) and its DDS: the state writer and neighbours'
/// reader of its cell, and the conversions of its samples.
struct PilotIo final : Pilot::Port {
  PilotIo(Shared& sh, std::uint32_t wanted) : s(sh), core(*this, sh.dropped, sh.log, newNonce(), wanted) {}
  ~PilotIo() override {
    if (cell) {
      detachCell(*cell);
      cell.reset(); // its reader's filter reads `near`: the reader goes first
    }
  }

  /// The state writer in the UAV's cell and the neighbours' reader of the 3 x 3 cells around it
  /// (or both in the one partition), the reader behind a content filter of the UAV's own.
  struct CellIo {
    /// `read_in` empty (comms radio): the writer only.
    CellIo(Shared& s, const std::string& write_in, const std::vector<std::string>& read_in, NearFilter* near)
        : pub(s.pp, dds::Qos().partition({write_in})),
          // No dispose when this writer goes for the next cell's: the UAV is not gone.
          w(pub, s.topics.uav_state(), qos::neighbourState()) {
      if (!read_in.empty()) {
        sub.emplace(s.pp, dds::Qos().partition(read_in));
        topic.emplace(filtered(s, near));
        r.emplace(*sub, *topic, qos::neighbourState());
        c.emplace(r->get());
      }
    }
    static dds::Topic<swarmnet_msg_UavState> filtered(Shared& s, NearFilter* near) {
      dds::Topic<swarmnet_msg_UavState> t(s.pp, qos::state(s.lease));
      if (near != nullptr) {
        t.setFilter(&NearFilter::accept, near);
      }
      return t;
    }
    dds::Publisher pub;
    dds::Writer<swarmnet_msg_UavState> w;
    std::optional<dds::Subscriber> sub;
    std::optional<dds::Topic<swarmnet_msg_UavState>> topic;
    std::optional<dds::Reader<swarmnet_msg_UavState>> r;
    std::optional<dds::ReadCondition> c;
  };
  /// Attaches (or detaches) the cell reader's condition, if it has one.
  void attachCell(CellIo& io) {
    if (io.c) {
      s.ws.attach(io.c->get(), kData);
    }
  }
  void detachCell(CellIo& io) {
    if (io.c) {
      s.ws.detach(io.c->get());
    }
  }

  // Pilot::Port
  void sendRequest(const SlotRequestOut& r) override { s.w_req.write(toMsg(r, s.process_nonce)); }
  void sendCommand(const CommandOut& c) override { s.w_cmd.write(toMsg(c)); }
  void publishState(const StateOut& st) override {
    if (cell || s.io) {
      (s.io ? s.io->w : cell->w).write(toMsg(st));
    }
  }
  void startMission(const Scenario& mission, const Vec2& start) override {
    s.setComms(mission.comms);
    cells.emplace(interest::reach(mission));
    near.radius = interest::filterRadius(mission);
    near.set(start);
    if (cell) {
      detachCell(*cell);
      cell.reset();
    }
    moveCell(start);
  }
  void moveTo(const Vec2& p) override {
    near.set(p);
    moveCell(p);
  }
  void granted() override { s.onGranted(*this); }

  /// The UAV is at `p`: moves its state writer and neighbours' reader when its cell changes.
  void moveCell(const Vec2& p) {
    if (s.io) {
      return; // the process's shared writer and reader
    }
    const bool radio = core.radio();
    if (!s.cells || radio) {
      if (!cell) {
        cell = std::make_unique<CellIo>(s, interest::kOnePartition,
                                        radio ? std::vector<std::string>{} : std::vector<std::string>{interest::kOnePartition},
                                        s.filter ? &near : nullptr);
        attachCell(*cell);
      }
      return;
    }
    if (!cells || !cells->update(p)) {
      return;
    }
    // The new cell's first, then the old one goes.
    auto next = std::make_unique<CellIo>(s, interest::cellPartition(*cells->cell()), cells->neighbourhood(),
                                         s.filter ? &near : nullptr);
    attachCell(*next);
    if (cell) {
      detachCell(*cell);
    }
    cell = std::move(next);
  }

  /// A sample of one of the world's per-UAV topics (its state, or its radio frame), handed over by
  /// id: an instance change may say the world is gone; a valid one is checked by `check(m, why)`
  /// (a drop with the reason otherwise), its writer noted as the world's, then given to `take(m)`.
  template <typename M, typename Check, typename Take>
  void onWorldTopic(const M& m, const dds_sample_info_t& info, std::uint64_t& writer, const char* what, Check check,
                    Take take) {
    if (!info.valid_data) {
      core.onInstanceChange(m.id, metaOf(info), writer, what);
      return;
    }
    std::string why;
    if (!check(m, core.uavCount(), core.maxSpeed(), &why)) {
      s.dropped.drop(std::string(what) + ": " + why);
      return;
    }
    writer = info.publication_handle;
    take(m);
  }
  /// The world's state of this UAV (comms direct).
  void onWorldSample(const swarmnet_msg_WorldUavState& m, const dds_sample_info_t& info) {
    onWorldTopic(m, info, core.worldWriter(), "world state", checkWorldState,
                 [this](const auto& w) { core.onWorldState(fromMsg(w)); });
  }
  /// A radio frame of this UAV (comms radio): its fix and what it heard.
  void onFrameSample(const swarmnet_msg_RadioFrame& m, const dds_sample_info_t& info) {
    onWorldTopic(m, info, core.frameWriter(), "radio frame", checkRadioFrame,
                 [this](const auto& f) { core.onFrame(fromMsg(f), heardOf(f)); });
  }

  /// The neighbours' states of the UAV's own cell reader.
  void poll() {
    if (cell && cell->r) {
      s.peer_samples += cell->r->take([&](const swarmnet_msg_UavState& m, const dds_sample_info_t& info) {
        if (!info.valid_data) {
          if (info.instance_state != DDS_IST_ALIVE) {
            core.onPeerGone(m.id); // its agent is gone (or left these cells): its state is no longer used
          }
          return;
        }
        onPeerSample(m, nullptr);
      });
    }
  }
  /// A neighbour's state; `bad`: the check's verdict when the caller made it already (the
  /// process's shared reader, which also applies this UAV's own filter here).
  void onPeerSample(const swarmnet_msg_UavState& m, const std::string* bad) {
    if (bad != nullptr && !(core.mission() != nullptr && (!s.filter || NearFilter::accept(&m, &near)))) {
      return;
    }
    if (m.id == core.id() || core.mission() == nullptr) {
      return;
    }
    std::string why;
    if (bad != nullptr) {
      why = *bad;
    } else {
      checkUavState(m, core.uavCount(), core.maxSpeed(), &why);
    }
    core.onPeerState(peerOf(m), why);
  }

  Shared& s;
  std::unique_ptr<CellIo> cell;
  NearFilter near; ///< the filter of cell's reader (~PilotIo deletes that reader first)
  std::optional<interest::CellTracker> cells;
  Pilot core;
};

struct AgentApp::Impl {
  Impl(AgentOptions o, std::shared_ptr<spdlog::logger> l)
      : opt(std::move(o)),
        sh(opt, std::move(l)),
        r_mission(sh.pp, sh.topics.mission(), qos::mission()),
        r_route(sh.pp, sh.topics.route(), qos::route()),
        r_grant(sh.own, sh.topics.slot_grant(), qos::grant()), // this process's grants only
        r_picture(sh.pp, sh.topics.picture(), qos::picture()),
        c_mission(r_mission.get()),
        c_route(r_route.get()),
        c_grant(r_grant.get()),
        c_picture(r_picture.get()) {
    sh.ws.attach(sh.g_stop.get(), kStop);
    for (auto e : {c_mission.get(), c_route.get(), c_grant.get(), c_picture.get()}) {
      sh.ws.attach(e, kData);
    }
    const std::vector<std::uint32_t> wanted = opt.ids.empty() ? std::vector<std::uint32_t>{opt.id} : opt.ids;
    std::vector<Pilot*> cores;
    for (const std::uint32_t w : wanted) {
      pilots.push_back(std::make_unique<PilotIo>(sh, w));
      cores.push_back(&pilots.back()->core);
    }
    crew.emplace(std::move(cores));
    if (wanted.front() != 0) {
      sh.world_ids.lo = *std::min_element(wanted.begin(), wanted.end());
      sh.world_ids.hi = *std::max_element(wanted.begin(), wanted.end());
    }
    // The radio frames' reader from the start (its partition is this process's): matched before the
    // first grant. The world's states and the neighbours' are read only under comms direct
    // (Shared::setComms, once the mission says so).
    sh.radio = std::make_unique<Shared::RadioIn>(sh); // its samples come through on_frames (run)
    sh.on_granted = [this](PilotIo& p) { granted(p); };
  }

  /// A slot granted: its UAV's world state may have come already.
  void granted(PilotIo& p) {
    const std::uint32_t id = p.core.id();
    if (pilots.size() == 1) {
      sh.world_ids.lo = id; // an auto slot: now the one id is known
      sh.world_ids.hi = id;
    }
    by_id.clear();
    for (const auto& q : pilots) {
      if (q->core.id() != 0) {
        by_id[q->core.id()] = q.get();
      }
    }
    if (const auto it = sh.unclaimed.find(id); it != sh.unclaimed.end()) {
      const auto [m, info] = it->second;
      sh.unclaimed.erase(it);
      p.onWorldSample(m, info);
    }
    if (const auto it = sh.unclaimed_frames.find(id); it != sh.unclaimed_frames.end()) {
      const auto kept = std::move(it->second);
      sh.unclaimed_frames.erase(it);
      p.core.onFrame(kept.first, kept.second);
    }
  }
  std::map<std::uint32_t, PilotIo*> by_id;
  ~Impl() {
    on_frames.reset(); // first: it reads the pilots
    pilots.clear(); // their readers first (filters read the pilots)
    if (sh.io && sh.io->c) {
      sh.ws.detach(sh.io->c->get());
    }
    if (sh.world) {
      sh.ws.detach(sh.world->c.get());
    }
    if (sh.status_in) {
      sh.ws.detach(sh.status_in->c.get());
    }
  }

  AgentOptions opt;
  Shared sh;
  dds::Reader<swarmnet_msg_Mission> r_mission;
  dds::Reader<swarmnet_msg_Route> r_route;
  dds::Reader<swarmnet_msg_SlotGrant> r_grant;
  dds::Reader<swarmnet_msg_ThreatPicture> r_picture;
  dds::ReadCondition c_mission, c_route, c_grant, c_picture;
  std::vector<std::unique_ptr<PilotIo>> pilots;
  std::optional<Crew> crew; ///< the pilots' cores (made once they are)

  /// Takes a reader's valid samples, each turned by `convert(m, &why)` into what the pilots take
  /// (a drop with the reason when it cannot be), and hands it to each pilot by `give`.
  template <typename M, typename Convert, typename Give>
  void fanOut(dds::Reader<M>& r, const char* what, Convert convert, Give give) {
    r.take([&](const M& m, const dds_sample_info_t& info) {
      if (!info.valid_data) {
        return;
      }
      std::string why;
      auto v = convert(m, &why);
      if (!v) {
        sh.dropped.drop(what + why);
        return;
      }
      for (const auto& p : pilots) {
        give(p->core, *v);
      }
    });
  }

  void poll() {
    r_mission.take([&](const swarmnet_msg_Mission& m, const dds_sample_info_t& info) {
      if (!info.valid_data) {
        return;
      }
      if (!crew->wants(m.run_id)) {
        return;
      }
      try {
        auto sc = std::make_shared<const Scenario>(scenarioFromMission(m));
        for (const auto& p : pilots) {
          p->core.onMission(sc, m.run_id);
        }
      } catch (const ScenarioError& e) {
        sh.dropped.drop(std::string("mission: ") + e.what());
      }
    });
    r_grant.take([&](const swarmnet_msg_SlotGrant& g, const dds_sample_info_t& info) {
      if (!info.valid_data) {
        return;
      }
      for (const auto& p : pilots) {
        if (g.agent_nonce != p->core.nonce()) {
          continue;
        }
        if (std::string why; !checkSlotGrant(g, p->core.grantCheckCount(g.run_id), &why)) {
          sh.dropped.drop(why);
          continue;
        }
        p->core.onGrant(grantOf(g), opt.lease_s, Clock::now());
      }
    });
    for (const auto& p : pilots) {
      p->core.maybeStart(); // before the states: the world may grant and send the first state together
    }
    fanOut(r_route, "route: ", routeFromMsg, [](Pilot& p, const RouteData& r) { p.onRoute(r); });
    fanOut(
        r_picture, "threat picture: ",
        [](const swarmnet_msg_ThreatPicture& m, std::string* why) { return pictureFromMsg(m, kMaxPictureThreats, why); },
        [](Pilot& p, const SwarmPicture& pic) { p.onPicture(pic); });
    if (sh.status_in) {
      sh.status_samples += sh.status_in->r.take([&](const swarmnet_msg_SwarmStatus& m, const dds_sample_info_t& info) {
        if (!info.valid_data) {
          if (info.instance_state != DDS_IST_ALIVE) {
            for (const auto& p : pilots) {
              p->core.onStatusGone();
            }
          }
          return;
        }
        const StatusUpdate status = statusOf(m);
        for (const auto& p : pilots) {
          p->core.onStatus(status);
        }
      });
    }
    if (sh.world) {
      sh.world_samples += sh.world->r.take([&](const swarmnet_msg_WorldUavState& m, const dds_sample_info_t& info) {
        if (const auto it = by_id.find(m.id); it != by_id.end()) {
          it->second->onWorldSample(m, info);
        } else if (info.valid_data) {
          swarmnet_msg_WorldUavState kept = m;
          kept.reach_ids = {0, 0, nullptr, false}; // the sample is a loan: the list is not kept
          sh.unclaimed[m.id] = {kept, info};
        }
      });
    }
    takeFrames();
    for (const auto& p : pilots) {
      p->poll();
    }
    if (sh.io && sh.io->r) {
      std::string bad;
      sh.peer_samples += sh.io->r->take([&](const swarmnet_msg_UavState& m, const dds_sample_info_t& info) {
        bad.clear();
        const Scenario* ms = nullptr; // one mission for all: the process's
        for (const auto& p : pilots) {
          if (p->core.mission() != nullptr) {
            ms = p->core.mission();
            break;
          }
        }
        if (info.valid_data && ms != nullptr &&
            !checkUavState(m, static_cast<std::uint32_t>(ms->uavs.size()), ms->behavior.max_speed, &bad) && bad.empty()) {
          bad = "not sound";
        }
        for (const auto& p : pilots) {
          if (!info.valid_data) {
            if (info.instance_state != DDS_IST_ALIVE) {
              p->core.onPeerGone(m.id);
            }
          } else {
            p->onPeerSample(m, &bad);
          }
        }
      });
    }
  }

  /// The radio frames (comms radio). Runs on Cyclone's receive thread as they come (on_frames,
  /// under `mu`), and in poll: a lock-step tick's command leaves from the thread that received the
  /// frame, with no wake-up of the agent's thread between (dds::OnDataAvailable).
  void takeFrames() {
    sh.frame_samples += sh.radio->r.take([&](const swarmnet_msg_RadioFrame& m, const dds_sample_info_t& info) {
      if (const auto it = by_id.find(m.id); it != by_id.end()) {
        it->second->onFrameSample(m, info);
      } else if (info.valid_data) {
        std::string why;
        if (checkRadioFrame(m, UINT32_MAX, 1e300, &why)) {
          sh.unclaimed_frames[m.id] = {fromMsg(m), heardOf(m)}; // copied: the sample is a loan
        } else {
          sh.dropped.drop("radio frame: " + why);
        }
      }
    });
  }

  /// on_frames: the frames, then the commands they complete. Sent now, or (K UAVs in the process,
  /// whose commands go out in batches) once every flying UAV of the process has answered the newest
  /// tick: Cyclone calls this for each frame, and a batch a frame would be K packets, not a few.
  void onFrames() {
    takeFrames();
    if (crew->commandAll(Clock::now())) {
      sh.flush(); // else the main loop flushes too, should a frame never come
    }
  }

  std::string describe() const {
    if (pilots.size() == 1) {
      const std::uint32_t wanted = pilots.front()->core.requestedId();
      return wanted != 0 ? "UAV " + std::to_string(wanted) : "any free UAV slot";
    }
    return std::to_string(pilots.size()) + " UAVs";
  }

  int run(ShutdownSignal& shutdown) {
    const auto hook = shutdown.onSignal([this](int) {
      try {
        sh.g_stop.set(true);
      } catch (...) {
      }
    });
    std::unique_lock<std::mutex> lock(mu); // released only while the agent waits
    on_frames.emplace(sh.radio->r.get(), mu, [this] { onFrames(); },
                      [this](const std::exception& e) { sh.log->error("taking the radio frames: {}", e.what()); });
    sh.log->info("agent up on domain {}, asking the world for {}", opt.dds.domain_id, describe());
    auto next_request = Clock::now();
    auto next_assert = Clock::now();
    auto next_wait_log = Clock::now() + std::chrono::seconds(5);
    const auto t_start = Clock::now();
    int rc = 0;
    while (!shutdown.requested()) {
      sh.ws.wait(DDS_MSECS(100), lock);
      poll();
      if (const auto refusals = crew->refusals(); !refusals.empty()) {
        for (const std::string& why : refusals) {
          sh.log->error("the world refused a UAV slot: {}", why);
        }
        rc = kRefused;
        break;
      }
      const auto now = Clock::now();
      const bool request_now = now >= next_request;
      const Crew::Round round = crew->round(now, request_now);
      sh.flush();
      if (now >= next_assert) {
        // MANUAL_BY_TOPIC liveliness (qos::commandWriter): the world takes a silent agent for gone.
        sh.w_cmd.assertLiveliness();
        sh.w_req.assertLiveliness();
        next_assert = now + std::chrono::nanoseconds(qos::livelinessAssertPeriod(sh.lease));
      }
      if (request_now) {
        next_request = now + (round.any_refused_once ? std::chrono::milliseconds(500) : std::chrono::seconds(1));
      }
      if (round.any_waiting_mission && now >= next_wait_log) {
        sh.log->info("waiting for {}", round.any_without_slot ? "a world to grant a UAV slot" : "the world's mission");
        next_wait_log = now + std::chrono::seconds(5);
      }
      if (round.all_finished) {
        sh.log->info("run finished");
        logSamples(t_start);
        if (!opt.persist) {
          return 0;
        }
        crew->endRun();
      }
    }
    if (rc == 0) {
      sh.log->info("stopping on signal {}", shutdown.signal());
    }
    logSamples(t_start);
    return rc;
  }

  /// The lock of the agent's state: the agent's thread holds it except while it waits, and the
  /// frames' listener takes it.
  std::mutex mu;
  std::optional<dds::OnDataAvailable> on_frames; ///< removed first (~Impl), before what it touches

  /// What this process took from DDS, for bench/scale.sh.
  void logSamples(Clock::time_point since) {
    const std::uint64_t ticks = crew->ticks(), missed = crew->missed(), heard = crew->heard();
    sh.log->info("samples taken: peers {}, world {}, radio frames {}, status {} over {} ticks ({} UAVs, {:.2f} s)",
                 sh.peer_samples, sh.world_samples, sh.frame_samples, sh.status_samples, ticks, pilots.size(),
                 std::chrono::duration<double>(Clock::now() - since).count());
    sh.log->info("neighbour states missed: {} of {} (gaps of one or two ticks)", missed, missed + heard);
  }
};

AgentApp::AgentApp(AgentOptions options, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(log))) {}
AgentApp::~AgentApp() = default;
int AgentApp::run(ShutdownSignal& shutdown) { return impl_->run(shutdown); }

} // namespace swarmnet::agent
