#include "swarmnet/scenario.hpp"

#include "swarmnet/params.hpp"

#include "choice_list.hpp"
#include "plain_threats.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstddef>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace swarmnet {

const char* toString(ClockMode m) { return m == ClockMode::Lockstep ? "lockstep" : "realtime"; }
const char* toString(CommsMode m) { return m == CommsMode::Direct ? "direct" : "radio"; }
const char* toString(ThreatEvent::Kind k) {
  switch (k) {
    case ThreatEvent::Kind::Add: return "add_threat";
    case ThreatEvent::Kind::Remove: return "remove_threat";
    case ThreatEvent::Kind::Move: return "move_threat";
  }
  return "?";
}

namespace {

using detail::choiceList;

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

  /// A threat id: a whole number >= 1 (the range is checked by validateScenario()).
  std::uint32_t threatId(const YAML::Node& node, const std::string& key) const {
    const double v = number(node, key);
    if (v < 1 || v > 4.0e9 || v != std::floor(v)) {
      fail(key, "expected a threat id (1, 2, ...: the scenario's threats in order, then the added ones), got '" +
                    node.Scalar() + "'", &node);
    }
    return static_cast<std::uint32_t>(v);
  }

  /// A whole number in [0, max]: plain digits are read exactly (a seed may need all 64 bits), any
  /// other number (1e3) must be whole and exact in a double.
  std::uint64_t wholeNumber(const YAML::Node& node, const std::string& key, std::uint64_t max) const {
    if (!node.IsScalar()) {
      fail(key, "expected a whole number >= 0", &node);
    }
    const std::string text = node.Scalar();
    std::uint64_t v = 0;
    if (!text.empty() && text.find_first_not_of("0123456789") == std::string::npos) {
      errno = 0;
      const unsigned long long u = std::strtoull(text.c_str(), nullptr, 10);
      if (errno == ERANGE) {
        fail(key, "must be at most " + std::to_string(max) + ", got " + text, &node);
      }
      v = u;
    } else {
      const double d = number(node, key); // not a number at all: that error
      if (!(d >= 0.0) || d != std::floor(d) || d > 9007199254740992.0) { // 2^53: beyond, doubles skip integers
        fail(key, "expected a whole number >= 0, got " + text, &node);
      }
      v = static_cast<std::uint64_t>(d);
    }
    if (v > max) {
      fail(key, "must be at most " + std::to_string(max) + ", got " + text, &node);
    }
    return v;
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

/// Reads the table rows whose yaml_key starts with `prefix` ("" or "weights.") from the mapping
/// `map` at `path` ("behavior", "behavior.weights"): first its keys are checked (allowed: the
/// rows' next key part, a nested mapping's name included), then its own rows are read in table
/// order, then each nested mapping, recursively. A row it does not give keeps its value.
void readBehaviorParams(const Reader& r, const YAML::Node& map, const std::string& path, const std::string& prefix,
                        BehaviorParams& bp) {
  std::set<std::string> allowed;
  std::vector<const BehaviorParamSpec*> own; // this mapping's own rows
  std::vector<std::string> nested; // in table order of first appearance
  for (const auto& p : behaviorParamTable()) {
    const std::string key = p.yaml_key;
    if (key.compare(0, prefix.size(), prefix) != 0) {
      continue;
    }
    const auto dot = key.find('.', prefix.size());
    const std::string name = key.substr(prefix.size(), dot == std::string::npos ? std::string::npos : dot - prefix.size());
    const bool is_new = allowed.insert(name).second;
    if (dot == std::string::npos) {
      own.push_back(&p);
    } else if (is_new) {
      nested.push_back(name);
    }
  }
  r.checkKeys(map, path, allowed);
  for (const BehaviorParamSpec* p : own) {
    const std::string name = std::string(p->yaml_key).substr(prefix.size());
    if (p->bound != Bound::Flag) {
      bp.*p->member = r.number(map, path, name, false, bp.*p->member);
    } else if (const YAML::Node n = map[name]) {
      const std::string t = r.text(n, path + "." + name);
      if (t != "true" && t != "false") {
        r.fail(path + "." + name, "expected true or false, got '" + t + "'", &n);
      }
      bp.*p->member = t == "true" ? 1.0 : 0.0;
    }
  }
  for (const auto& name : nested) {
    if (const YAML::Node sub = map[name]) {
      readBehaviorParams(r, sub, path + "." + name, prefix + name + ".", bp);
    }
  }
}

/// Reads the rows of a settings table (world_params.def, planner_params.def, radio_params.def)
/// from the mapping `map` at `path` ("world", "planner", "radio"): its keys are checked against the
/// table's, each row present is read by its type, a required row must be there, and an unset row
/// (0 when absent) given must lie in its range at once (its error names the line). The other
/// ranges are validateScenario()'s, so that a mission received over DDS is checked the same way.
template <class S>
void readSettings(const Reader& r, const YAML::Node& map, const std::string& path,
                  const std::vector<SettingSpec<S>>& table, S& out) {
  std::set<std::string> allowed;
  for (const auto& row : table) {
    allowed.insert(row.yaml_key);
  }
  r.checkKeys(map, path, allowed);
  for (const auto& row : table) {
    const std::string key = path + "." + row.yaml_key;
    const YAML::Node n = map[row.yaml_key];
    if (!n) {
      if (row.presence.kind == param::Presence::Required) {
        r.fail(key, "missing", &map);
      }
      continue;
    }
    std::visit(
        [&](auto member) {
          auto& v = out.*member;
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, double>) {
            v = r.number(n, key);
            if (row.presence.kind == param::Presence::Unset && !row.range.contains(v)) {
              r.fail(key, row.range.must(nullptr) + " [" + row.unit + "] (leave the key out for " + row.presence.absent +
                              "), got " + n.Scalar(), &n);
            }
          } else if constexpr (std::is_same_v<T, bool>) {
            const std::string t = r.text(n, key);
            if (t != "true" && t != "false") {
              r.fail(key, "expected true or false, got '" + t + "'", &n);
            }
            v = t == "true";
          } else if constexpr (std::is_integral_v<T>) {
            v = static_cast<T>(r.wholeNumber(n, key, std::numeric_limits<T>::max())); // the range: validateScenario()
          } else {
            const std::string t = r.text(n, key);
            bool found = false;
            for (const auto& c : param::choices(T{})) {
              if (t == c.name) {
                v = c.value;
                found = true;
              }
            }
            if (!found) {
              r.fail(key, "expected " + choiceList<T>() + ", got '" + t + "'", &n);
            }
          }
        },
        row.member);
  }
}

// radio: {model: disc, range: 40, loss: 0.1, latency_ticks: 1, seed: 7, hold_ticks: 3}.
void readRadio(const Reader& r, const YAML::Node& rn, RadioParams& radio) {
  readSettings(r, rn, "radio", radioParamTable(), radio);
  if (!rn["hold_ticks"]) {
    // A radio that loses or delays states: fly a few ticks on the newest one heard. The parsed
    // Scenario holds the effective value (the mission carries it as it is).
    radio.hold_ticks = radio.model == RadioModel::Perfect ? 0 : 3;
  }
}

} // namespace

// events: [{t: 5, add_threat: [x, y, r]}, {t: 9, remove_threat: ID}, {t: 0, move_threat: {id: ID, velocity: [vx, vy]}}]
// Ids of added threats are given here, in list order; validateScenario() checks the rest.
void readEvents(const Reader& r, const YAML::Node& ev, Scenario& s) {
  if (!ev.IsSequence()) {
    r.fail("events", "expected a list of {t: T, add_threat | remove_threat | move_threat: ...}", &ev);
  }
  std::uint32_t next_id = static_cast<std::uint32_t>(s.threats.size()) + 1;
  for (std::size_t i = 0; i < ev.size(); ++i) {
    const std::string key = "events[" + std::to_string(i) + "]";
    const YAML::Node e = ev[i];
    r.checkKeys(e, key, {"t", "add_threat", "remove_threat", "move_threat"});
    ThreatEvent out;
    out.t = r.number(e, key, "t", true, 0.0);
    const int actions = (e["add_threat"] ? 1 : 0) + (e["remove_threat"] ? 1 : 0) + (e["move_threat"] ? 1 : 0);
    if (actions != 1) {
      r.fail(key, "expected exactly one of add_threat, remove_threat, move_threat", &e);
    }
    if (const YAML::Node a = e["add_threat"]) {
      const std::string k = key + ".add_threat";
      if (!a.IsSequence() || a.size() != 3) {
        r.fail(k, "expected [x, y, radius]", &a);
      }
      out.kind = ThreatEvent::Kind::Add;
      out.threat.center = {r.number(a[0], k + "[0]"), r.number(a[1], k + "[1]")};
      out.threat.radius = r.number(a[2], k + "[2]");
      out.id = next_id++;
    } else if (const YAML::Node rm = e["remove_threat"]) {
      out.kind = ThreatEvent::Kind::Remove;
      out.id = r.threatId(rm, key + ".remove_threat");
    } else {
      const YAML::Node m = e["move_threat"];
      const std::string k = key + ".move_threat";
      if (!m.IsMap()) {
        r.fail(k, "expected {id: ID, velocity: [vx, vy]}", &m);
      }
      r.checkKeys(m, k, {"id", "velocity"});
      out.kind = ThreatEvent::Kind::Move;
      out.id = r.threatId(r.required(m, k, "id"), k + ".id");
      out.velocity = r.point(r.required(m, k, "velocity"), k + ".velocity");
    }
    s.events.push_back(out);
  }
}

Scenario parseScenario(const std::string& text, const std::string& source) {
  Reader r(source);
  YAML::Node root;
  const detail::PlainThreats plain = detail::plainThreats(text);
  try {
    root = YAML::Load(plain.used ? plain.text : text);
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
  r.checkKeys(root, "",
              {"name", "clock", "world", "threats", "target", "uavs", "planner", "behavior", "radio", "events"});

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

  readSettings(r, r.required(root, "", "world"), "world", worldParamTable(), s.world);

  const YAML::Node threats = r.required(root, "", "threats");
  if (!threats.IsSequence()) {
    r.fail("threats", "expected a list of [x, y, radius]", &threats);
  }
  s.threats = plain.threats; // the plain block, read above (then the node is an empty list)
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
    readSettings(r, p, "planner", plannerParamTable(), s.planner);
  }

  if (const YAML::Node b = root["behavior"]) {
    readBehaviorParams(r, b, "behavior", "", s.behavior);
  }

  if (const YAML::Node rn = root["radio"]) {
    readRadio(r, rn, s.radio);
  }

  if (const YAML::Node ev = root["events"]) {
    readEvents(r, ev, s);
  }

  validateScenario(s);
  return s;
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
