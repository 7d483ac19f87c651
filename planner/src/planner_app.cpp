#include "swarmnet/planner/planner_app.hpp"

#include "swarmnet/convert.hpp"
#include "swarmnet/interest.hpp"
#include "swarmnet/planner/route_planner.hpp"
#include "swarmnet/qos.hpp"
#include "swarmnet/topics.hpp"

#include <spdlog/fmt/fmt.h>

#include <chrono>
#include <optional>

namespace swarmnet::planner {

namespace {
constexpr dds_attach_t kStop = 1;
constexpr dds_attach_t kData = 2;
} // namespace

struct PlannerApp::Impl {
  Impl(PlannerOptions o, std::shared_ptr<spdlog::logger> l)
      : opt(std::move(o)),
        log(std::move(l)),
        pp(opt.dds),
        topics(pp, qos::kDefaultLease),
        w_route(pp, topics.route(), qos::route()),
        r_mission(pp, topics.mission(), qos::mission()),
        sub_end(pp, dds::Qos().partition({interest::kRunEndPartition})),
        r_status(sub_end, topics.status(), qos::status()),
        r_picture(pp, topics.picture(), qos::picture()),
        c_mission(r_mission.get()),
        c_status(r_status.get()),
        c_picture(r_picture.get()),
        g_stop(pp),
        ws(pp) {
    ws.attach(g_stop.get(), kStop);
    ws.attach(c_mission.get(), kData);
    ws.attach(c_status.get(), kData);
    ws.attach(c_picture.get(), kData);
  }

  PlannerOptions opt;
  std::shared_ptr<spdlog::logger> log;
  dds::Participant pp;
  dds::SwarmTopics topics;
  dds::Writer<swarmnet_msg_Route> w_route;
  dds::Reader<swarmnet_msg_Mission> r_mission;
  /// The status that ends a run, in its own partition: the world writes a status every tick, and
  /// the planner needs only the last (a filter would drop the others only after each had come in).
  dds::Subscriber sub_end;
  dds::Reader<swarmnet_msg_SwarmStatus> r_status;
  dds::Reader<swarmnet_msg_ThreatPicture> r_picture;
  dds::ReadCondition c_mission, c_status, c_picture;
  dds::GuardCondition g_stop;
  dds::WaitSet ws;
  RoutePlanner planner;
  std::uint64_t run_id = 0;
  std::optional<Scenario> mission;     ///< of run_id, with the command line's overrides
  std::optional<SwarmPicture> picture; ///< the newest threat picture of run_id
  std::uint32_t planned_picture = 0;   ///< the picture the last route was planned on (0: the mission)
  bool planned = false;                ///< a route of run_id was published
  bool finished = false;
  RateLimiter bad_limiter;

  /// Plans the route of the mission (no picture: its threats, from swarmStart) or of a threat picture
  /// (its threats at its time, from its replan point) and publishes it.
  void plan(const SwarmPicture* on) {
    const Scenario& s = *mission;
    if (on != nullptr) {
      planner.setPicture(*on);
      planner.setTarget(s.target);
    } else {
      planner.setMission(s);
    }
    PlannerConfig config = PlannerConfig::from(s.planner);
    config.exact = opt.exact;
    config.cutoff_tolerance = opt.cutoff_tolerance;
    planner.setConfig(config);
    const auto t0 = std::chrono::steady_clock::now();
    planner.update();
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const Route& r = planner.route();
    planned_picture = on != nullptr ? on->version : 0;
    planned = true;
    if (!r.found) {
      log->error("no route found for mission '{}'{}", s.name,
                 on != nullptr ? fmt::format(" on threat picture {}", on->version) : std::string());
      return;
    }
    RouteData d = planner.routeData(on);
    d.run_id = run_id;
    RouteMessage msg(d);
    w_route.write(msg.msg());
    log->info("route {:#010x} for run {:#018x} ({}): {} waypoints, length {:.1f} m, cost {:.6g}, min clearance {:.1f} m "
              "({} mode, k = {}), planned in {:.1f} ms",
              d.version, run_id, d.reason, d.waypoints.size(), d.length, d.cost, r.min_clearance, d.mode, d.k, ms);
  }

  /// What the newest mission and picture ask for, each once: when the mission replans, the route
  /// of the newest threat picture (the world publishes version 1, the threats at the start, with
  /// the mission; a planner that starts mid-run gets the newest); else the mission's route.
  void replanIfDue() {
    if (!mission) {
      return;
    }
    if (!mission->planner.replan) {
      if (!planned) {
        plan(nullptr);
      }
    } else if (picture && picture->run_id == run_id && (!planned || planned_picture != picture->version)) {
      plan(&*picture);
    }
  }

  void warnBad(const std::string& what) {
    std::uint64_t held = 0;
    if (bad_limiter.allow(held)) {
      log->warn("dropped a bad {}", what);
    }
  }

  int run(ShutdownSignal& shutdown) {
    const auto hook = shutdown.onSignal([this](int) {
      try {
        g_stop.set(true);
      } catch (...) {
      }
    });
    log->info("planner up on domain {}", opt.dds.domain_id);
    while (!shutdown.requested()) {
      ws.wait(DDS_MSECS(200));
      r_mission.take([&](const swarmnet_msg_Mission& m, const dds_sample_info_t& info) {
        if (!info.valid_data || m.run_id == run_id) {
          return;
        }
        try {
          Scenario sc = scenarioFromMission(m);
          applyOverrides(sc.planner, opt);
          mission = std::move(sc);
          run_id = m.run_id;
          planned = false;
          if (picture && picture->run_id != run_id) {
            picture.reset();
          }
        } catch (const ScenarioError& e) {
          warnBad(std::string("mission: ") + e.what());
        }
      });
      r_picture.take([&](const swarmnet_msg_ThreatPicture& m, const dds_sample_info_t& info) {
        if (!info.valid_data) {
          return;
        }
        std::string why;
        auto p = pictureFromMsg(m, kMaxPictureThreats, &why);
        if (!p) {
          warnBad("threat picture: " + why);
          return;
        }
        if (replaces(*p, picture)) {
          picture = std::move(*p);
        }
      });
      try {
        replanIfDue();
      } catch (const std::exception& e) { // a mission or picture the planner cannot use
        warnBad(std::string("input: ") + e.what());
      }
      r_status.take([&](const swarmnet_msg_SwarmStatus& m, const dds_sample_info_t& info) {
        if (info.valid_data && m.run_id == run_id && run_id != 0 && m.phase == swarmnet_msg_RUN_FINISHED) {
          finished = true;
        }
      });
      if (finished && !opt.persist) {
        log->info("run finished");
        return 0;
      }
      finished = false;
    }
    log->info("stopping on signal {}", shutdown.signal());
    return 0;
  }
};

void applyOverrides(PlannerParams& p, const PlannerOptions& options) {
  if (options.cost) {
    p.mode = *options.cost;
  }
  if (options.k) {
    p.k = *options.k;
  }
  if (options.length_scale) {
    p.length_scale = *options.length_scale;
  }
}

PlannerApp::PlannerApp(PlannerOptions options, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(log))) {}
PlannerApp::~PlannerApp() = default;
int PlannerApp::run(ShutdownSignal& shutdown) { return impl_->run(shutdown); }

} // namespace swarmnet::planner
