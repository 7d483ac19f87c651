#include "swarmnet/planner/planner_app.hpp"

#include "swarmnet/convert.hpp"
#include "swarmnet/planner/route_planner.hpp"
#include "swarmnet/qos.hpp"
#include "swarmnet/topics.hpp"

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
        w_route(pp, topics.route, qos::route()),
        r_mission(pp, topics.mission, qos::mission()),
        r_status(pp, topics.status, qos::status()),
        c_mission(r_mission.get()),
        c_status(r_status.get()),
        g_stop(pp),
        ws(pp) {
    ws.attach(g_stop.get(), kStop);
    ws.attach(c_mission.get(), kData);
    ws.attach(c_status.get(), kData);
  }

  PlannerOptions opt;
  std::shared_ptr<spdlog::logger> log;
  dds::Participant pp;
  dds::SwarmTopics topics;
  dds::Writer<swarmnet_msg_Route> w_route;
  dds::Reader<swarmnet_msg_Mission> r_mission;
  dds::Reader<swarmnet_msg_SwarmStatus> r_status;
  dds::ReadCondition c_mission, c_status;
  dds::GuardCondition g_stop;
  dds::WaitSet ws;
  RoutePlanner planner;
  std::uint64_t run_id = 0;
  bool finished = false;
  RateLimiter bad_limiter;

  void plan(const swarmnet_msg_Mission& m) {
    Scenario s = scenarioFromMission(m);
    applyOverrides(s.planner, opt);
    planner.setMission(s);
    PlannerConfig config = PlannerConfig::from(s.planner);
    config.exact = opt.exact;
    config.cutoff_tolerance = opt.cutoff_tolerance;
    planner.setConfig(config);
    planner.update();
    const Route& r = planner.route();
    if (!r.found) {
      log->error("no route found for mission '{}'", s.name);
      return;
    }
    RouteData d;
    d.run_id = m.run_id;
    d.version = planner.version();
    d.waypoints = r.waypoints;
    d.cost = r.cost;
    d.length = r.length;
    d.threat_cost = r.threat_cost;
    d.k = r.k;
    d.length_scale = r.length_scale;
    d.mode = toString(r.mode);
    d.voronoi_edges = planner.graph().voronoiSegments();
    RouteMessage msg(d);
    w_route.write(msg.msg());
    run_id = m.run_id;
    log->info("route {:#010x} for run {:#018x}: {} waypoints, length {:.1f} m, cost {:.6g}, min clearance {:.1f} m ({} mode, k = {})",
              d.version, run_id, d.waypoints.size(), d.length, d.cost, r.min_clearance, d.mode, d.k);
  }

  int run(ShutdownSignal& shutdown) {
    shutdown.onSignal([this](int) {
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
          plan(m);
        } catch (const std::exception& e) { // a bad mission (ScenarioError) or one the planner cannot use
          std::uint64_t held = 0;
          if (bad_limiter.allow(held)) {
            log->warn("dropped a bad mission: {}", e.what());
          }
        }
      });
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
