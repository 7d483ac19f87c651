#include "swarmnet/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace swarmnet {

const char* toString(ClockMode m) { return m == ClockMode::Lockstep ? "lockstep" : "realtime"; }
const char* toString(CostMode m) { return m == CostMode::Paper ? "paper" : "safe"; }

namespace {

/// Reads one YAML document with key paths in every error message.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& problem, const YAML::Node* node = nullptr) const {
    std::ostringstream os;
    os << source_;
    if (node != nullptr && node->Mark().line >= 0) {
      os << ":" << node->Mark().line + 1;
    }
    os << ": ";
    if (!key.empty()) {
      os << "key '" << key << "': ";
    }
    os << problem;
    throw ScenarioError(os.str());
  }

  void checkKeys(const YAML::Node& map, const std::string& path, const std::set<std::string>& allowed) const {
    if (!map.IsMap()) {
      fail(path, "expected a mapping", &map);
    }
    std::set<std::string> seen;
    for (const auto& kv : map) {
      // A key may be any YAML node ({[1, 2]: x}, {? {a: b} : x}, {: x}); only a plain name can be ours.
      if (!kv.first.IsScalar()) {
        fail(path, "expected a plain key name, got a " + kindOf(kv.first) + " as a key", &kv.first);
      }
      const auto key = kv.first.Scalar();
      if (allowed.count(key) == 0) {
        std::string list;
        for (const auto& a : allowed) {
          list += (list.empty() ? "" : ", ") + a;
        }
        fail(join(path, key), "unknown key (allowed: " + list + ")", &kv.first);
      }
      // yaml-cpp keeps both entries of a repeated key and map[key] silently takes the first.
      if (!seen.insert(key).second) {
        fail(join(path, key), "given more than once", &kv.first);
      }
    }
  }

  static std::string kindOf(const YAML::Node& n) {
    switch (n.Type()) {
      case YAML::NodeType::Sequence: return "list";
      case YAML::NodeType::Map: return "mapping";
      case YAML::NodeType::Null: return "null (empty key)";
      default: return "scalar";
    }
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  double number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) {
      fail(key, "expected a number", &node);
    }
    const std::string text = node.Scalar();
    double v = 0.0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "expected a number, got '" + text + "'", &node);
    }
    if (!std::isfinite(v)) {
      fail(key, "must be a finite number, got '" + text + "'", &node);
    }
    return v;
  }

  double number(const YAML::Node& map, const std::string& path, const std::string& name, bool required,
                double fallback) const {
    const YAML::Node n = map[name];
    if (!n) {
      if (required) {
        fail(join(path, name), "missing", &map);
      }
      return fallback;
    }
    return number(n, join(path, name));
  }

  std::string text(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) {
      fail(key, "expected a string", &node);
    }
    return node.Scalar();
  }

  Vec2 point(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence() || node.size() != 2) {
      fail(key, "expected a point [x, y]", &node);
    }
    return {number(node[0], key + "[0]"), number(node[1], key + "[1]")};
  }

  YAML::Node required(const YAML::Node& map, const std::string& path, const std::string& name) const {
    const YAML::Node n = map[name];
    if (!n) {
      fail(join(path, name), "missing", &map);
    }
    return n;
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

} // namespace

Scenario parseScenario(const std::string& text, const std::string& source) {
  Reader r(source);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    std::ostringstream os;
    os << source << ":" << e.mark.line + 1 << ": not valid YAML: " << e.msg;
    throw ScenarioError(os.str());
  }
  if (!root || root.IsNull()) {
    r.fail("", "empty file: expected a mapping with keys world, threats, target, uavs");
  }
  if (!root.IsMap()) {
    r.fail("", "expected a mapping with keys world, threats, target, uavs at the top level", &root);
  }
  r.checkKeys(root, "", {"name", "clock", "world", "threats", "target", "uavs", "planner", "behavior"});

  Scenario s;
  s.source = source;
  if (root["name"]) {
    s.name = r.text(root["name"], "name");
  } else {
    auto stem = source.substr(source.find_last_of('/') + 1);
    s.name = stem.substr(0, stem.find_last_of('.'));
  }
  if (root["clock"]) {
    const YAML::Node cn = root["clock"];
    const auto c = r.text(cn, "clock");
    if (c == "lockstep") {
      s.clock = ClockMode::Lockstep;
    } else if (c == "realtime") {
      s.clock = ClockMode::Realtime;
    } else {
      r.fail("clock", "expected 'lockstep' or 'realtime', got '" + c + "'", &cn);
    }
  }

  const YAML::Node world = r.required(root, "", "world");
  r.checkKeys(world, "world", {"dt", "duration", "collision_radius", "target_radius"});
  s.world.dt = r.number(world, "world", "dt", true, 0.0);
  s.world.duration = r.number(world, "world", "duration", true, 0.0);
  s.world.collision_radius = r.number(world, "world", "collision_radius", true, 0.0);
  s.world.target_radius = r.number(world, "world", "target_radius", true, 0.0);

  const YAML::Node threats = r.required(root, "", "threats");
  if (!threats.IsSequence()) {
    r.fail("threats", "expected a list of [x, y, radius]", &threats);
  }
  for (std::size_t i = 0; i < threats.size(); ++i) {
    const std::string key = "threats[" + std::to_string(i) + "]";
    const YAML::Node t = threats[i];
    if (!t.IsSequence() || t.size() != 3) {
      r.fail(key, "expected [x, y, radius]", &t);
    }
    Threat th;
    th.center = {r.number(t[0], key + "[0]"), r.number(t[1], key + "[1]")};
    th.radius = r.number(t[2], key + "[2]");
    s.threats.push_back(th);
  }

  s.target = r.point(r.required(root, "", "target"), "target");

  const YAML::Node uavs = r.required(root, "", "uavs");
  if (!uavs.IsSequence()) {
    r.fail("uavs", "expected a list of [x, y] start positions", &uavs);
  }
  for (std::size_t i = 0; i < uavs.size(); ++i) {
    s.uavs.push_back(r.point(uavs[i], "uavs[" + std::to_string(i) + "]"));
  }

  if (const YAML::Node p = root["planner"]) {
    r.checkKeys(p, "planner", {"k", "cost", "clearance"});
    s.planner.k = r.number(p, "planner", "k", false, s.planner.k);
    s.planner.clearance = r.number(p, "planner", "clearance", false, s.planner.clearance);
    if (p["cost"]) {
      const YAML::Node cn = p["cost"];
      const auto c = r.text(cn, "planner.cost");
      if (c == "paper") {
        s.planner.mode = CostMode::Paper;
      } else if (c == "safe") {
        s.planner.mode = CostMode::Safe;
      } else {
        r.fail("planner.cost", "expected 'paper' or 'safe', got '" + c + "'", &cn);
      }
    }
  }

  if (const YAML::Node b = root["behavior"]) {
    auto& bp = s.behavior;
    const std::map<std::string, double*> fields = {
        {"d", &bp.desired_distance},
        {"r", &bp.sense_radius},
        {"l", &bp.safety_margin},
        {"v", &bp.migration_speed},
        {"max_speed", &bp.max_speed},
        {"max_accel", &bp.max_accel},
        {"threat_push_max", &bp.threat_push_max},
        {"threat_gain", &bp.threat_gain},
        {"path_radius", &bp.path_radius},
        {"path_predict_time", &bp.path_predict_time},
        {"path_lookahead", &bp.path_lookahead},
        {"migration_lookahead", &bp.migration_lookahead},
        {"arrival_radius", &bp.arrival_radius},
        {"response_time", &bp.response_time},
    };
    std::set<std::string> allowed{"weights"};
    for (const auto& f : fields) {
      allowed.insert(f.first);
    }
    r.checkKeys(b, "behavior", allowed);
    for (const auto& f : fields) {
      *f.second = r.number(b, "behavior", f.first, false, *f.second);
    }
    if (const YAML::Node w = b["weights"]) {
      r.checkKeys(w, "behavior.weights", {"neighbour", "threat", "migration", "path"});
      bp.w_neighbour = r.number(w, "behavior.weights", "neighbour", false, bp.w_neighbour);
      bp.w_threat = r.number(w, "behavior.weights", "threat", false, bp.w_threat);
      bp.w_migration = r.number(w, "behavior.weights", "migration", false, bp.w_migration);
      bp.w_path = r.number(w, "behavior.weights", "path", false, bp.w_path);
    }
  }

  validateScenario(s);
  return s;
}

void validateScenario(Scenario& s) {
  const std::string& src = s.source.empty() ? std::string("scenario") : s.source;
  auto fail = [&](const std::string& key, const std::string& problem) {
    throw ScenarioError(src + ": key '" + key + "': " + problem);
  };
  auto positive = [&](double v, const std::string& key) {
    if (!std::isfinite(v) || !(v > 0.0)) {
      fail(key, "must be a finite number > 0, got " + std::to_string(v));
    }
  };
  auto nonNegative = [&](double v, const std::string& key) {
    if (!std::isfinite(v) || v < 0.0) {
      fail(key, "must be a finite number >= 0, got " + std::to_string(v));
    }
  };
  positive(s.world.dt, "world.dt");
  positive(s.world.duration, "world.duration");
  if (s.world.dt > s.world.duration) {
    fail("world.dt", "must not exceed world.duration");
  }
  nonNegative(s.world.collision_radius, "world.collision_radius");
  positive(s.world.target_radius, "world.target_radius");
  if (!isFinite(s.target)) {
    fail("target", "must be finite");
  }
  for (std::size_t i = 0; i < s.threats.size(); ++i) {
    const auto& t = s.threats[i];
    const std::string key = "threats[" + std::to_string(i) + "]";
    if (!isFinite(t.center)) {
      fail(key, "centre must be finite");
    }
    positive(t.radius, key + "[2]");
    if ((s.target - t.center).norm() <= t.radius) {
      fail("target", "lies inside threat " + std::to_string(i + 1) + " (" + key + ")");
    }
  }
  if (s.uavs.empty()) {
    fail("uavs", "no UAVs: the list must hold at least one [x, y] start position");
  }
  for (std::size_t i = 0; i < s.uavs.size(); ++i) {
    const std::string key = "uavs[" + std::to_string(i) + "]";
    if (!isFinite(s.uavs[i])) {
      fail(key, "must be finite");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (s.uavs[j] == s.uavs[i]) {
        fail(key, "duplicate start point: same as uavs[" + std::to_string(j) + "] (UAV " + std::to_string(j + 1) + ")");
      }
    }
    for (std::size_t t = 0; t < s.threats.size(); ++t) {
      if ((s.uavs[i] - s.threats[t].center).norm() < s.threats[t].radius) {
        s.warnings.push_back(key + " (UAV " + std::to_string(i + 1) + ") starts inside threat " + std::to_string(t + 1) +
                             " (threats[" + std::to_string(t) + "]); the start is not counted as a threat entry");
      }
    }
  }
  if (!(s.planner.k >= 0.0 && s.planner.k <= 1.0)) {
    fail("planner.k", "must lie in [0, 1], got " + std::to_string(s.planner.k));
  }
  nonNegative(s.planner.clearance, "planner.clearance");
  const auto& b = s.behavior;
  positive(b.desired_distance, "behavior.d");
  positive(b.sense_radius, "behavior.r");
  if (b.sense_radius <= b.desired_distance) {
    fail("behavior.r", "the sense radius must be larger than behavior.d");
  }
  nonNegative(b.safety_margin, "behavior.l");
  positive(b.migration_speed, "behavior.v");
  positive(b.max_speed, "behavior.max_speed");
  positive(b.max_accel, "behavior.max_accel");
  nonNegative(b.threat_push_max, "behavior.threat_push_max");
  nonNegative(b.threat_gain, "behavior.threat_gain");
  nonNegative(b.path_radius, "behavior.path_radius");
  nonNegative(b.path_predict_time, "behavior.path_predict_time");
  nonNegative(b.path_lookahead, "behavior.path_lookahead");
  nonNegative(b.migration_lookahead, "behavior.migration_lookahead");
  nonNegative(b.arrival_radius, "behavior.arrival_radius");
  positive(b.response_time, "behavior.response_time");
  nonNegative(b.w_neighbour, "behavior.weights.neighbour");
  nonNegative(b.w_threat, "behavior.weights.threat");
  nonNegative(b.w_migration, "behavior.weights.migration");
  nonNegative(b.w_path, "behavior.weights.path");
}

Scenario loadScenarioFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw ScenarioError(path + ": cannot open the scenario file");
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return parseScenario(ss.str(), path);
}

Vec2 swarmStart(const Scenario& s) {
  Vec2 c = Vec2::Zero();
  for (const auto& u : s.uavs) {
    c += u;
  }
  return s.uavs.empty() ? c : Vec2(c / static_cast<double>(s.uavs.size()));
}

} // namespace swarmnet
