#include "swarmnet/view/view_app.hpp"

#include "swarmnet/convert.hpp"
#include "swarmnet/interest.hpp"
#include "swarmnet/logging.hpp"
#include "swarmnet/qos.hpp"
#include "swarmnet/topics.hpp"
#include "swarmnet/view/replay.hpp"

#include <chrono>
#include <cmath>
#include <csignal>
#include <list>
#include <optional>
#include <thread>

namespace swarmnet::view {

namespace {

constexpr dds_attach_t kStop = 1;
constexpr dds_attach_t kData = 2;

UavMark markOf(swarmnet_msg_UavStatus s) {
  switch (s) {
    case swarmnet_msg_UAV_ACTIVE: return UavMark::Active;
    case swarmnet_msg_UAV_ARRIVED: return UavMark::Arrived;
    case swarmnet_msg_UAV_LOST: return UavMark::Lost;
    default: return UavMark::Waiting;
  }
}

const char* phaseOf(swarmnet_msg_RunPhase p) {
  switch (p) {
    case swarmnet_msg_RUN_RUNNING: return "running";
    case swarmnet_msg_RUN_FINISHED: return "finished";
    default: return "waiting";
  }
}

bool finite(std::initializer_list<double> vs) {
  for (double v : vs) {
    if (!std::isfinite(v)) {
      return false;
    }
  }
  return true;
}

ServerOptions serverOptions(const ViewOptions& o) {
  ServerOptions s = o.server;
  s.live = o.replay.empty();
  return s;
}

} // namespace

std::optional<UavFix> fixFromMsg(const swarmnet_msg_WorldUavState& s, std::uint32_t uav_count, double max_speed,
                                 double max_accel, std::string* why) {
  if (!checkWorldState(s, uav_count, max_speed, why) ||
      !checkSafetyNote(s.id, s.safety_change, s.safety_relaxed, max_accel, why)) {
    return std::nullopt;
  }
  return UavFix{s.id, s.x, s.y, s.vx, s.vy, markOf(s.status), SafetyNote{s.safety_change, s.safety_relaxed}};
}

/// The readers of a monitor: every topic the page shows, each as its writer offers it.
struct Bus {
  Bus(const dds::DomainOptions& o)
      : pp(o),
        topics(pp, qos::kDefaultLease),
        sub_world(pp, dds::Qos().partition({interest::kWorldPartition})),
        r_mission(pp, topics.mission(), qos::mission()),
        r_picture(pp, topics.picture(), qos::picture()),
        r_route(pp, topics.route(), qos::route()),
        r_world(sub_world, topics.world_state(), qos::state(qos::kDefaultLease)),
        r_status(pp, topics.status(), qos::status()),
        r_hit(pp, topics.hit(), qos::event()),
        r_fault(pp, topics.fault(), qos::event()),
        g_stop(pp),
        ws(pp) {
    ws.attach(g_stop.get(), kStop);
    for (dds_entity_t r : {r_mission.get(), r_picture.get(), r_route.get(), r_world.get(), r_status.get(), r_hit.get(), r_fault.get()}) {
      conditions.emplace_back(r);
      ws.attach(conditions.back().get(), kData);
    }
  }
  dds::Participant pp;
  dds::SwarmTopics topics;
  dds::Subscriber sub_world;
  dds::Reader<swarmnet_msg_Mission> r_mission;
  dds::Reader<swarmnet_msg_ThreatPicture> r_picture;
  dds::Reader<swarmnet_msg_Route> r_route;
  dds::Reader<swarmnet_msg_WorldUavState> r_world;
  dds::Reader<swarmnet_msg_SwarmStatus> r_status;
  dds::Reader<swarmnet_msg_HitEvent> r_hit;
  dds::Reader<swarmnet_msg_FaultEvent> r_fault;
  std::list<dds::ReadCondition> conditions;
  dds::GuardCondition g_stop;
  dds::WaitSet ws;
};

struct ViewApp::Impl {
  Impl(const ViewOptions& o, std::shared_ptr<spdlog::logger> l)
      : opt(o),
        log(std::move(l)),
        state(o.replay.empty() ? RunView("live") : loadRun(o.replay)),
        server(serverOptions(o), state, log),
        dropped(log) {
    if (o.replay.empty()) {
      bus.emplace(o.dds);
    }
  }

  ViewOptions opt;
  std::shared_ptr<spdlog::logger> log;
  ViewState state;
  HttpServer server;
  std::optional<Bus> bus;
  DroppedSamples dropped;
  double now_t = 0.0; ///< [s] the newest simulation time seen
  std::uint32_t uav_count = 0;
  double max_speed = 0.0;
  double max_accel = 0.0;
  bool finished = false;        ///< the newest status said the run ended
  /// What came for a run before its mission did (each of these is sent once, not every tick):
  /// applied when that mission comes. Bounded: a rogue stream of run ids cannot grow it.
  static constexpr std::size_t kMaxEarly = 4096;
  std::vector<RouteData> early_routes;
  std::vector<SwarmPicture> early_pictures;
  std::vector<std::pair<std::uint64_t, HitMark>> early_hits;
  /// The tick being assembled when it was first seen, and when: a tick is timed from its first fix.
  std::optional<std::uint64_t> timed_tick;
  std::chrono::steady_clock::time_point timed_since{};
  std::uint64_t seen_frames = 0;

  /// Takes everything that came and folds it into the model. True when something changed.
  bool takeAll() {
    Bus& b = *bus;
    bool changed = false;
    state.update([&](RunView& v) {
      b.r_mission.take([&](const swarmnet_msg_Mission& m, const dds_sample_info_t& info) {
        if (!info.valid_data) {
          return;
        }
        try {
          const Scenario s = scenarioFromMission(m);
          if (m.run_id != v.runId() || !v.hasMission()) {
            now_t = 0.0; // a new run's clock and ticks
            timed_tick.reset();
            log->info("mission '{}': run {:#018x}, {} UAVs, {} threats", s.name, m.run_id, s.uavs.size(), s.threats.size());
          }
          const bool fresh = !v.hasMission() || m.run_id != v.runId();
          v.setMission(s, m.run_id);
          if (fresh) {
            applyEarly(v, m.run_id);
          }
          uav_count = static_cast<std::uint32_t>(s.uavs.size());
          max_speed = s.behavior.max_speed;
          max_accel = s.behavior.max_accel;
          changed = true;
        } catch (const std::exception& e) {
          dropped.drop(std::string("mission: ") + e.what());
        }
      });
      const bool ours = v.hasMission();
      const std::uint64_t run = v.runId();
      b.r_picture.take([&](const swarmnet_msg_ThreatPicture& m, const dds_sample_info_t& info) {
        if (!info.valid_data) {
          return;
        }
        std::string why;
        if (auto p = pictureFromMsg(m, kMaxPictureThreats, &why)) {
          if (!ours || m.run_id != run) {
            keepEarly(early_pictures, std::move(*p));
            return;
          }
          v.setPicture(*p);
          changed = true;
        } else {
          dropped.drop("threat picture: " + why);
        }
      });
      b.r_world.take([&](const swarmnet_msg_WorldUavState& s, const dds_sample_info_t& info) {
        if (!info.valid_data || !ours || s.run_id != run) {
          return;
        }
        std::string why;
        const std::optional<UavFix> fix = fixFromMsg(s, uav_count, max_speed, max_accel, &why);
        if (!fix) {
          dropped.drop("world state: " + why);
          return;
        }
        v.addFix(s.tick, s.t, *fix);
        now_t = std::max(now_t, s.t);
      });
      b.r_route.take([&](const swarmnet_msg_Route& m, const dds_sample_info_t& info) {
        if (!info.valid_data) {
          return;
        }
        std::string why;
        if (auto r = routeFromMsg(m, &why)) {
          if (!ours || m.run_id != run) {
            keepEarly(early_routes, std::move(*r));
            return;
          }
          v.setRoute(r->version, r->picture_version, r->reason, now_t, r->cost, r->length, r->waypoints, r->voronoi_edges);
          changed = true;
        } else {
          dropped.drop("route: " + why);
        }
      });
      b.r_status.take([&](const swarmnet_msg_SwarmStatus& s, const dds_sample_info_t& info) {
        if (!info.valid_data || !ours || s.run_id != run) {
          return;
        }
        if (!std::isfinite(s.t)) {
          dropped.drop("swarm status: time not finite");
          return;
        }
        StatusPoint p;
        p.t = s.t;
        p.arrived = s.arrived_count;
        p.active = s.active_count;
        p.lost = s.lost_count;
        p.entries = s.threat_entries;
        p.collisions = s.collisions;
        readMetrics(s, p);
        v.addStatus(p, phaseOf(s.phase), s.success);
        finished = s.phase == swarmnet_msg_RUN_FINISHED;
        now_t = std::max(now_t, s.t);
        changed = true;
      });
      b.r_hit.take([&](const swarmnet_msg_HitEvent& h, const dds_sample_info_t& info) {
        if (!info.valid_data) {
          return;
        }
        if (!finite({h.t, h.x, h.y, h.depth})) {
          dropped.drop("hit event: a number is not finite");
          return;
        }
        const std::optional<HitKind> kind = fromMsg(h.kind);
        if (!kind) {
          dropped.drop("hit event: unknown kind " + std::to_string(static_cast<long long>(h.kind)));
          return;
        }
        HitMark mark{*kind, h.uav_id, h.other_id, h.t, h.x, h.y, h.depth};
        if (!ours || h.run_id != run) {
          keepEarly(early_hits, {h.run_id, std::move(mark)});
          return;
        }
        v.addHit(mark);
        changed = true;
      });
      b.r_fault.take([&](const swarmnet_msg_FaultEvent& f, const dds_sample_info_t& info) {
        if (!info.valid_data || !ours) {
          return;
        }
        if (!std::isfinite(f.t)) {
          dropped.drop("fault event: time not finite");
          return;
        }
        const std::optional<FaultKind> kind = fromMsg(f.kind);
        if (!kind) {
          dropped.drop("fault event: unknown kind " + std::to_string(static_cast<long long>(f.kind)));
          return;
        }
        v.addFault(FaultMark{*kind, f.uav_id, f.t});
        changed = true;
      });
      // A tick whose fixes stopped coming (a UAV lost on it) or the run's last: shown as it is.
      const auto now = std::chrono::steady_clock::now();
      if (v.assembling() && timed_tick != v.assemblingTick()) {
        timed_tick = v.assemblingTick();
        timed_since = now;
      }
      v.flushFrame(now - timed_since > std::chrono::milliseconds(150) || finished);
      changed = changed || v.frameSeq() != seen_frames;
      seen_frames = v.frameSeq();
    });
    return changed;
  }

  template <typename T>
  static void keepEarly(std::vector<T>& list, T item) {
    if (list.size() >= kMaxEarly) {
      list.erase(list.begin());
    }
    list.push_back(std::move(item));
  }

  /// A mission came: what came before it for its run goes into the model, the rest is dropped.
  void applyEarly(RunView& v, std::uint64_t run) {
    for (const auto& p : early_pictures) {
      if (p.run_id == run) {
        v.setPicture(p);
      }
    }
    for (const auto& r : early_routes) {
      if (r.run_id == run) {
        v.setRoute(r.version, r.picture_version, r.reason, now_t, r.cost, r.length, r.waypoints, r.voronoi_edges);
      }
    }
    for (const auto& [id, h] : early_hits) {
      if (id == run) {
        v.addHit(h);
      }
    }
    early_pictures.clear();
    early_routes.clear();
    early_hits.clear();
  }

  /// The metrics the world sends with the status (issue 12); a value it marks as not measured stays NaN.
  static void readMetrics(const swarmnet_msg_SwarmStatus& s, StatusPoint& p) {
    if (!s.metrics_valid) {
      return;
    }
    auto keep = [](double v, bool valid) { return valid && std::isfinite(v) ? v : std::nan(""); };
    p.order = keep(s.order, true);
    p.safety = keep(s.safety, true);
    p.union_ = keep(s.union_metric, true);
    p.connectivity = keep(s.connectivity, s.connectivity >= 0.0);
    p.min_separation = keep(s.min_separation, s.min_separation >= 0.0);
    p.min_clearance = keep(s.min_clearance, s.clearance_valid);
  }

  int runLive(ShutdownSignal& shutdown) {
    Bus& b = *bus;
    const auto hook = shutdown.onSignal([&b](int) { b.g_stop.set(true); });
    std::thread web([this] { server.run(); });
    for (;;) {
      (void)b.ws.wait(DDS_MSECS(100)); // data or the stop; on a timeout too, a quiet tick is flushed
      if (shutdown.requested()) {
        break;
      }
      if (takeAll()) {
        server.notify();
      }
    }
    server.stop();
    web.join();
    log->info("stopped ({})", shutdown.signal() == SIGTERM ? "SIGTERM" : "SIGINT");
    return 0;
  }

  int runReplay(ShutdownSignal& shutdown) {
    const auto hook = shutdown.onSignal([this](int) { server.stop(); });
    server.run();
    return 0;
  }
};

ViewApp::ViewApp(const ViewOptions& options, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(options, std::move(log))) {}

ViewApp::~ViewApp() = default;

std::string ViewApp::url() const {
  std::string host = impl_->opt.server.bind;
  if (host.find(':') != std::string::npos) {
    host = "[" + host + "]";
  }
  return "http://" + host + ":" + std::to_string(impl_->server.port()) + "/";
}

int ViewApp::run(ShutdownSignal& shutdown) {
  return impl_->bus ? impl_->runLive(shutdown) : impl_->runReplay(shutdown);
}

} // namespace swarmnet::view
