#include "config/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "config/params_loader.hpp"
#include "config/units.hpp"

namespace hil::config {
namespace {

// A strict view of one YAML mapping: every key must be consumed, each value is checked.
class Map {
 public:
  Map(const YAML::Node& n, std::string path, const std::string& file) : n_(n), path_(std::move(path)), file_(file) {
    if (n_ && !n_.IsNull() && !n_.IsMap())
      throw ConfigError(file_, path_, Text(n_), "is not a mapping", "a mapping of keys to values");
    if (n_ && n_.IsMap()) {  // yaml-cpp keeps one of two equal keys silently: refuse them
      std::set<std::string> seen;
      for (const auto& kv : n_)
        if (!seen.insert(kv.first.Scalar()).second)
          throw ConfigError(file_, Key(kv.first.Scalar()), Text(kv.second), "is given twice", "each key once");
    }
  }
  ~Map() = default;

  bool Has(const std::string& k) const { return n_ && n_.IsMap() && n_[k]; }
  std::string Key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }

  double Number(const std::string& k, double lo, double hi, const std::string& expected,
                std::optional<double> def = std::nullopt) {
    used_.insert(k);
    if (!Has(k)) {
      if (def) return *def;
      throw ConfigError(file_, Key(k), std::string(kMissingValue), "is missing", expected);
    }
    const YAML::Node v = n_[k];
    if (!v.IsScalar() || v.Tag() == "!") throw ConfigError(file_, Key(k), Text(v), "is not a number", expected);
    double d;
    try {
      d = v.as<double>();
    } catch (const YAML::Exception&) {
      throw ConfigError(file_, Key(k), Text(v), "is not a number", expected);
    }
    if (!std::isfinite(d) || d < lo || d > hi) throw ConfigError(file_, Key(k), Text(v), "is out of range", expected);
    return d;
  }
  std::string String(const std::string& k, std::optional<std::string> def = std::nullopt) {
    used_.insert(k);
    if (!Has(k)) {
      if (def) return *def;
      throw ConfigError(file_, Key(k), std::string(kMissingValue), "is missing", "a string");
    }
    const YAML::Node v = n_[k];
    if (!v.IsScalar()) throw ConfigError(file_, Key(k), Text(v), "is not a string", "a string");
    return v.Scalar();
  }
  bool Bool(const std::string& k, bool def) {
    used_.insert(k);
    if (!Has(k)) return def;
    const YAML::Node v = n_[k];
    bool b;
    if (!v.IsScalar() || !YAML::convert<bool>::decode(v, b))
      throw ConfigError(file_, Key(k), Text(v), "is not a boolean", "true or false");
    return b;
  }
  YAML::Node Child(const std::string& k) {
    used_.insert(k);
    return Has(k) ? n_[k] : YAML::Node();
  }
  /// Rejects keys that were not asked for.
  void Finish() const {
    if (!n_ || !n_.IsMap()) return;
    for (const auto& kv : n_) {
      const std::string k = kv.first.Scalar();
      if (!used_.count(k))
        throw ConfigError(file_, Key(k), Text(kv.second), "is an unknown key", "one of the keys in docs/scenarios.md");
    }
  }
  static std::string Text(const YAML::Node& v) { return YamlText(v); }

 private:
  YAML::Node n_;
  std::string path_;
  const std::string& file_;
  std::set<std::string> used_;
};

int WinchIndex(const YAML::Node& v, const std::string& key, const std::string& file) {
  if (v && v.IsScalar())
    for (int i = 0; i < 8; ++i)
      if (v.Scalar() == kCableNames[static_cast<std::size_t>(i)]) return i;
  throw ConfigError(file, key, Map::Text(v), "is not a winch", "one of T1, T2, T3, T4, M1, M2, M3, M4");
}

}  // namespace

Criteria DefaultCriteria(const Params& p) {
  Criteria c;
  c.final_depth_error_m = p.planner.limit_depth_error_m;
  c.speed_error_avg_pct = p.planner.limit_speed_error_pct;
  c.heel_max_deg = p.planner.limit_heel_rad * kDegPerRad;
  c.trim_max_deg = p.planner.limit_trim_rad * kDegPerRad;
  return c;
}

const char* MissionStepName(MissionStep::Kind k) {
  switch (k) {
    case MissionStep::Kind::kStart:
      return "start";
    case MissionStep::Kind::kHold:
      return "hold";
    case MissionStep::Kind::kResume:
      return "resume";
    case MissionStep::Kind::kAbort:
      return "abort";
    case MissionStep::Kind::kEmergencyStop:
      return "emergency_stop";
  }
  return "?";
}

Scenario ParseScenario(const std::string& yaml_text, const std::string& file, const Criteria& defaults) {
  const YAML::Node root = ParseYamlDocument(yaml_text, file);
  if (!root || !root.IsMap())
    throw ConfigError(file, "", Map::Text(root), "is not a mapping", "a scenario (docs/scenarios.md)");
  Scenario s;
  s.source = file;
  Map top(root, "", file);
  s.name = top.String("name");
  if (s.name.empty() || s.name.size() > 63)
    throw ConfigError(file, "name", s.name, "has the wrong length", "1..63 characters");
  // The name is printed, and written into summary.json, junit.xml and the report as it is.
  constexpr const char* kPrintable = "printable UTF-8 text (no control characters)";
  if (!IsPrintableText(s.name)) throw ConfigError(file, "name", s.name, "is not printable text", kPrintable);
  s.description = top.String("description", std::string());
  std::string laid_out = s.description;  // line breaks and tabs may lay it out; nothing else
  std::replace_if(
      laid_out.begin(), laid_out.end(), [](char ch) { return ch == '\n' || ch == '\t'; }, ' ');
  if (!IsPrintableText(laid_out))
    throw ConfigError(file, "description", s.description, "is not printable text", kPrintable);
  const std::string mode = top.String("mode", std::string("lockstep"));
  if (mode == "lockstep") s.mode = ScenarioMode::kLockstep;
  else if (mode == "realtime") s.mode = ScenarioMode::kRealTime;
  else throw ConfigError(file, "mode", mode, "is not a mode", "lockstep or realtime");
  const double seed = top.Number("seed", 0, 4294967295.0, "an integer 0..4294967295", 1.0);
  if (seed != std::floor(seed))
    throw ConfigError(file, "seed", FormatNumber(seed), "is not an integer", "an integer 0..4294967295");
  s.seed = static_cast<std::uint64_t>(seed);
  s.duration_s = top.Number("duration_s", 1.0, 86400.0, "a duration in [1, 86400] s");
  {
    Map in(top.Child("initial"), "initial", file);
    s.initial_depth_m = in.Number("depth_m", 1.0, 100.0, "a depth in [1, 100] m");
    s.initial_heel_deg = in.Number("heel_deg", -5.0, 5.0, "an angle in [-5, 5] deg", 0.0);
    s.initial_trim_deg = in.Number("trim_deg", -5.0, 5.0, "an angle in [-5, 5] deg", 0.0);
    in.Finish();
  }
  const YAML::Node mission = top.Child("mission");
  // An empty list is a run the operators command from the panel (rig/dry_run.yaml).
  if (!mission || !mission.IsSequence())
    throw ConfigError(file, "mission", Map::Text(mission), "is not a list of steps",
                      "a list of steps, [] for none (docs/scenarios.md)");
  double last = -1.0;
  for (std::size_t i = 0; i < mission.size(); ++i) {
    const std::string key = "mission[" + std::to_string(i) + "]";
    Map m(mission[i], key, file);
    MissionStep st;
    st.at_s = m.Number("at_s", 0.0, s.duration_s, "a time in [0, duration_s] s");
    if (st.at_s < last)
      throw ConfigError(file, key + ".at_s", FormatNumber(st.at_s), "goes back in time", "steps in time order");
    last = st.at_s;
    const std::string c = m.String("command");
    if (c == "start") {
      st.kind = MissionStep::Kind::kStart;
      st.target_depth_m = m.Number("target_depth_m", 1.0, 100.0, "a depth in [1, 100] m");
      st.speed_m_per_min = m.Number("speed_m_per_min", 0.1, 3.5, "a speed in [0.1, 3.5] m/min");
    } else if (c == "hold") st.kind = MissionStep::Kind::kHold;
    else if (c == "resume") st.kind = MissionStep::Kind::kResume;
    else if (c == "abort") st.kind = MissionStep::Kind::kAbort;
    else if (c == "emergency_stop") st.kind = MissionStep::Kind::kEmergencyStop;
    else
      throw ConfigError(file, key + ".command", c, "is not a command", "start, hold, resume, abort or emergency_stop");
    m.Finish();
    s.mission.push_back(st);
  }
  const YAML::Node un = top.Child("uncertainties");
  if (un && !un.IsNull()) {
    if (!un.IsSequence())
      throw ConfigError(file, "uncertainties", Map::Text(un), "is not a list", "a list of per-winch uncertainties");
    for (std::size_t i = 0; i < un.size(); ++i) {
      const std::string key = "uncertainties[" + std::to_string(i) + "]";
      Map m(un[i], key, file);
      WinchUncertainty w;
      w.winch = WinchIndex(m.Child("winch"), key + ".winch", file);
      const auto spec = [&](const char* name, double max) {
        UncertaintySpec u;
        Map l(m.Child(name), key + "." + name, file);
        const std::string e = "a number in [-" + FormatNumber(max) + ", " + FormatNumber(max) + "]";
        u.regular = l.Number("regular", -max, max, e, 0.0);
        u.sudden = l.Number("sudden", -max, max, e, 0.0);
        u.offset = l.Number("offset", -max, max, e, 0.0);
        l.Finish();
        return u;
      };
      w.lambda1 = spec("lambda1", 1e3);
      w.lambda2 = spec("lambda2", 1e6);
      w.sudden_start_s = m.Number("sudden_start_s", 0.0, 86400.0, "a time in [0, 86400] s", 1e30);
      w.sudden_duration_s = m.Number("sudden_duration_s", 0.0, 86400.0, "a duration in [0, 86400] s", 0.0);
      w.offset_start_s = m.Number("offset_start_s", 0.0, 86400.0, "a time in [0, 86400] s", 1e30);
      m.Finish();
      s.uncertainties.push_back(w);
    }
  }
  {
    Map pl(top.Child("plant"), "plant", file);
    s.plant.net_buoyancy_error_pct = pl.Number("net_buoyancy_error_pct", -50.0, 50.0, "a percentage in [-50, 50]", 0.0);
    const YAML::Node anchors = pl.Child("anchor_offsets");
    if (anchors && !anchors.IsNull()) {
      if (!anchors.IsSequence())
        throw ConfigError(file, "plant.anchor_offsets", Map::Text(anchors), "is not a list",
                          "a list of {anchor, x_m, y_m, z_m}");
      std::set<int> seen;
      for (std::size_t i = 0; i < anchors.size(); ++i) {
        const std::string key = "plant.anchor_offsets[" + std::to_string(i) + "]";
        Map a(anchors[i], key, file);
        const double n = a.Number("anchor", 1.0, 4.0, "an anchor number 1..4");
        if (n != std::floor(n))
          throw ConfigError(file, key + ".anchor", FormatNumber(n), "is not an integer", "an anchor number 1..4");
        const int k = static_cast<int>(n);
        if (!seen.insert(k).second)
          throw ConfigError(file, key + ".anchor", FormatNumber(n), "is given twice", "each anchor once");
        auto& off = s.plant.anchor_offset_m[static_cast<std::size_t>(k - 1)];
        const char* e = "a length in [-10, 10] m";
        off[0] = a.Number("x_m", -10.0, 10.0, e, 0.0);
        off[1] = a.Number("y_m", -10.0, 10.0, e, 0.0);
        off[2] = a.Number("z_m", -10.0, 10.0, e, 0.0);
        a.Finish();
      }
    }
    pl.Finish();
  }
  {
    // world: lake (the default) | ideal | a mapping that starts from the lake and turns parts off.
    const YAML::Node w = top.Child("world");
    if (w && !w.IsNull()) {
      if (w.IsScalar()) {
        const std::string name = w.Scalar();
        if (name == "lake") s.world = WorldSpec::Lake();
        else if (name == "ideal") s.world = WorldSpec::Ideal();
        else throw ConfigError(file, "world", Map::Text(w), "is not a world", "lake, ideal or a mapping of its parts");
      } else {
        Map m(w, "world", file);
        WorldSpec& ws = s.world;
        ws.noise_scale = m.Number("noise_scale", 0.0, 100.0, "a factor in [0, 100]", 1.0);
        ws.current = m.Bool("current", true);
        ws.asymmetry = m.Bool("asymmetry", true);
        ws.winch_spread = m.Bool("winch_spread", true);
        ws.sample_and_hold = m.Bool("sample_and_hold", true);
        ws.sensor_resolution = m.Bool("sensor_resolution", true);
        m.Finish();
      }
    }
  }
  {
    Map c(top.Child("criteria"), "criteria", file);
    Criteria& k = s.criteria;
    k = defaults;
    k.final_depth_error_m =
        c.Number("final_depth_error_m", 0.0, 100.0, "a length in [0, 100] m", defaults.final_depth_error_m);
    k.speed_error_avg_pct =
        c.Number("speed_error_avg_pct", 0.0, 100.0, "a percentage in [0, 100]", defaults.speed_error_avg_pct);
    k.heel_max_deg = c.Number("heel_max_deg", 0.0, 90.0, "an angle in [0, 90] deg", defaults.heel_max_deg);
    k.trim_max_deg = c.Number("trim_max_deg", 0.0, 90.0, "an angle in [0, 90] deg", defaults.trim_max_deg);
    k.require_cruise = c.Bool("require_cruise", defaults.require_cruise);
    k.no_critical_alarms = c.Bool("no_critical_alarms", defaults.no_critical_alarms);
    c.Finish();
  }
  const YAML::Node faults = top.Child("faults");
  if (faults && !faults.IsNull() && !(faults.IsSequence() && faults.size() == 0))
    throw ConfigError(file, "faults", Map::Text(faults), "is not supported yet",
                      "an empty list (fault injection comes in a later issue)");
  top.Finish();
  return s;
}

Scenario LoadScenario(const std::string& path, const Criteria& defaults) {
  return ParseScenario(ReadTextFile(path), path, defaults);
}

Scenario LoadScenarioOrDefault(const std::string& path, const Criteria& defaults) {
  return path.empty() ? ParseScenario(std::string(DefaultScenarioYaml()), "built-in default.yaml", defaults)
                      : LoadScenario(path, defaults);
}

}  // namespace hil::config
