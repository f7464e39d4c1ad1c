#include "config/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "config/params_loader.hpp"
#include "config/units.hpp"
#include "hil_alarm_names.hpp"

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

// --- faults ---------------------------------------------------------------------------------

// What a kind of fault acts on (its names are config::FaultKindName's, its order
// config::AllFaultKinds's: one list of each).
enum class FaultTarget : std::uint8_t { kSignal, kWinch, kCable, kPlatform, kLake, kBus, kDds, kNode };
FaultTarget TargetOf(FaultKind k) {
  if (IsBusFault(k)) return FaultTarget::kBus;
  if (IsDdsFault(k)) return FaultTarget::kDds;
  if (IsNodeFault(k)) return FaultTarget::kNode;
  if (k <= FaultKind::kSensorDropout) return FaultTarget::kSignal;
  if (k <= FaultKind::kDriveReboot) return FaultTarget::kWinch;
  if (k == FaultKind::kCableSnap || k == FaultKind::kAnchorDrag) return FaultTarget::kCable;
  return k == FaultKind::kBuoyancyChange ? FaultTarget::kPlatform : FaultTarget::kLake;
}

std::string KindList() {
  std::string out;
  for (FaultKind k : AllFaultKinds()) out += (out.empty() ? "" : ", ") + std::string(FaultKindName(k));
  return out;
}

// A signal's range and unit in the plan (docs/scenarios.md, "Faults").
struct SignalRange {
  double max;       // |value| limit
  double max_rate;  // |drift| limit per second
  const char* unit;
};
SignalRange RangeOf(FaultSignal sig) {
  switch (sig) {
    case FaultSignal::kDepth:
      return {100.0, 1.0, "m"};
    case FaultSignal::kHeel:
    case FaultSignal::kTrim:
      return {10.0, 1.0, "deg"};
    case FaultSignal::kSpeed:
      return {100.0, 10.0, "rad/s"};
    case FaultSignal::kPressure:
      return {4e7, 1e6, "Pa"};
    default:
      return {0.0, 0.0, ""};
  }
}

constexpr const char* kSignalTargets =
    "depth1..depth4, heel, trim, speed_T1..speed_M4, pressure_T1..pressure_M4 (sensor_dropout: sensor_readings)";

void ParseSignal(const std::string& t, FaultSpec& f) {
  f.signal = FaultSignal::kNone;
  if (t.size() == 6 && t.compare(0, 5, "depth") == 0 && t[5] >= '1' && t[5] <= '4') {
    f.signal = FaultSignal::kDepth;
    f.index = t[5] - '1';
  } else if (t == "heel") {
    f.signal = FaultSignal::kHeel;
  } else if (t == "trim") {
    f.signal = FaultSignal::kTrim;
  } else if (t == "sensor_readings") {
    f.signal = FaultSignal::kSensorReadings;
  } else {
    for (const char* prefix : {"speed_", "pressure_"}) {
      const std::string pre(prefix);
      if (t.compare(0, pre.size(), pre) != 0) continue;
      for (int i = 0; i < 8; ++i)
        if (t.substr(pre.size()) == kCableNames[static_cast<std::size_t>(i)]) {
          f.signal = pre == "speed_" ? FaultSignal::kSpeed : FaultSignal::kPressure;
          f.index = i;
        }
    }
  }
}

// Two faults that cannot act on one thing at once: the same signal, or the same winch's valve,
// brake, leakage or supply, the same cable, the platform's buoyancy, the lake's current.
std::string SlotOf(const FaultSpec& f) {
  switch (f.kind) {
    case FaultKind::kValveStuck:
    case FaultKind::kValveInverted:
    case FaultKind::kValveGain:
      return "the valve of " + f.target;
    case FaultKind::kBrakeStuckOn:
    case FaultKind::kBrakeFails:
      return "the brake of " + f.target;
    case FaultKind::kLeakage:
      return "the leakage of " + f.target;
    case FaultKind::kSupplyPressure:
      return "the supply of " + f.target;
    case FaultKind::kDriveEmcy:
    case FaultKind::kDriveHeartbeatStop:
    case FaultKind::kDriveReboot:
      return "the drive of " + f.target;
    case FaultKind::kCableSnap:
    case FaultKind::kAnchorDrag:
      return "cable " + f.target;
    case FaultKind::kBuoyancyChange:
      return "the buoyancy";
    case FaultKind::kCurrentGust:
      return "the current";
    case FaultKind::kCanLoss:
    case FaultKind::kCanDelay:
    case FaultKind::kCanDuplicate:
    case FaultKind::kCanReorder:
    case FaultKind::kCanCorrupt:
    case FaultKind::kCanHold:
    case FaultKind::kCanBusOff:
    case FaultKind::kCanInject:
    case FaultKind::kCanBabble:
    case FaultKind::kCanBusLoad:
    case FaultKind::kCanErrorFrames:
      return std::string(FaultKindName(f.kind)) + " of " + f.target;
    case FaultKind::kDdsLoss:
    case FaultKind::kDdsDelay:
    case FaultKind::kDdsStale:
    case FaultKind::kDdsOutOfRange:
      return "the samples of " + f.target;  // one bridge fault per topic at a time
    case FaultKind::kNodeKill:
    case FaultKind::kNodeStop:
    case FaultKind::kNodeRestart:
      return "the process of " + f.target;
    default:
      return "signal " + f.target;
  }
}

// Two faults on one slot (SlotOf) at once are contradictory.
void CheckOverlap(const Scenario& s, const FaultSpec& f, const std::string& key, const std::string& kind,
                  const std::string& file) {
  const std::string slot = SlotOf(f);
  for (std::size_t j = 0; j < s.faults.size(); ++j) {
    const FaultSpec& o = s.faults[j];
    if (SlotOf(o) != slot) continue;
    if (f.start_s < o.end_s && o.start_s < f.end_s)
      throw ConfigError(file, key, kind + " on " + f.target + " from " + FormatNumber(f.start_s) + " s",
                        "overlaps faults[" + std::to_string(j) + "] (" + std::string(FaultKindName(o.kind)) + " from " +
                            FormatNumber(o.start_s) + " s) on " + slot,
                        "one fault on " + slot + " at a time");
  }
}

// A loss (can_loss, dds_loss): exactly one of `share` (of the `what` lost at random) and
// `every_nth`.
void ParseLoss(Map& m, FaultSpec& f, const std::string& key, const std::string& kind, const std::string& file,
               const std::string& what) {
  if (m.Has("every_nth") == m.Has("share"))
    throw ConfigError(file, key, kind, "needs exactly one of share and every_nth",
                      "share: a share in (0, 1] lost at random, or every_nth: an integer in [1, 1000000]");
  if (m.Has("share")) {
    f.share = m.Number("share", 1e-6, 1.0, "a share of the " + what + " in (0, 1]");
    return;
  }
  const double n = m.Number("every_nth", 1.0, 1e6, "an integer in [1, 1000000]");
  if (n != std::floor(n))
    throw ConfigError(file, key + ".every_nth", FormatNumber(n), "is not an integer", "an integer in [1, 1000000]");
  f.every_nth = static_cast<std::uint32_t>(n);
}

// A CAN fault (hil-faultbox, docs/scenarios.md "CAN faults"): its target and parameters.
void ParseBusFault(Map& m, FaultSpec& f, const std::string& key, const std::string& kind, const std::string& file) {
  const std::string tkey = key + ".target";
  const bool injects = f.kind == FaultKind::kCanInject || f.kind == FaultKind::kCanBabble ||
                       f.kind == FaultKind::kCanBusLoad || f.kind == FaultKind::kCanErrorFrames;
  const bool node_only = f.kind == FaultKind::kCanBusOff;
  f.target = m.String("target", std::string(injects ? "bus" : ""));
  const std::string& t = f.target;
  if (t == "bus") f.bus = FaultBusTarget::kBus;
  else if (injects && t == "to_cabinet") f.bus = FaultBusTarget::kToCabinet;
  else if (injects && t == "to_plant") f.bus = FaultBusTarget::kToPlant;
  else if (!injects && t == "from_cabinet") f.bus = FaultBusTarget::kFromCabinet;
  else if (!injects && t == "from_plant") f.bus = FaultBusTarget::kFromPlant;
  else if (!injects && t == "speed_controller") f.bus = FaultBusTarget::kNode, f.index = 8;
  else if (!injects)
    for (int i = 0; i < 8; ++i)
      if (t == kCableNames[static_cast<std::size_t>(i)]) f.bus = FaultBusTarget::kNode, f.index = i;
  if (node_only && f.bus != FaultBusTarget::kNode) f.bus = FaultBusTarget::kNone;
  if (f.bus == FaultBusTarget::kNone)
    throw ConfigError(file, tkey, t.empty() ? std::string(kMissingValue) : t, "is not a target of " + kind,
                      injects     ? "bus (the default), to_cabinet or to_plant: where the frames go"
                      : node_only ? "a node: T1..M4 (a drive) or speed_controller"
                                  : "from_cabinet, from_plant, bus, a drive T1..M4 or speed_controller");
  if (f.start_s <= 0.0)
    throw ConfigError(file, key + ".at_s", FormatNumber(f.start_s), "is not after the start for " + kind,
                      "a time > 0 s (the nodes' frames of joining pass the fault box untouched)");
  const auto share = [&] { f.share = m.Number("share", 1e-6, 1.0, "a share of the frames in (0, 1]", 1.0); };
  switch (f.kind) {
    case FaultKind::kCanLoss:
      ParseLoss(m, f, key, kind, file, "frames");
      break;
    case FaultKind::kCanDelay:
      f.delay_s = m.Number("delay_s", 0.0, 1.0, "a delay in [0, 1] s");
      f.jitter_s = m.Number("jitter_s", 0.0, 1.0, "a jitter in [0, 1] s", 0.0);
      if (!(f.delay_s + f.jitter_s > 0.0))
        throw ConfigError(file, key + ".delay_s", FormatNumber(f.delay_s), "with no jitter delays nothing",
                          "delay_s or jitter_s > 0 s");
      break;
    case FaultKind::kCanDuplicate:
    case FaultKind::kCanReorder:
    case FaultKind::kCanCorrupt:
      share();
      break;
    case FaultKind::kCanInject:
    case FaultKind::kCanBabble: {
      // An identifier as CAN people write it: 0x201 or 513.
      const YAML::Node idn = m.Child("can_id");
      long long id = -1;
      try {
        if (idn && idn.IsScalar()) id = idn.as<long long>();
      } catch (const YAML::Exception&) {
      }
      if (id < 0 || id > 0x7FF)
        throw ConfigError(file, key + ".can_id", idn ? Map::Text(idn) : std::string(kMissingValue),
                          idn ? "is not an 11-bit identifier" : "is missing",
                          "an integer in [0, 0x7FF] (hex as 0x201)");
      f.can_id = static_cast<std::uint32_t>(id);
      f.rate_hz = m.Number("rate_hz", 0.1, 20000.0, "a rate in [0.1, 20000] frames a second");
      if (f.kind == FaultKind::kCanBabble) {
        f.dlc = 8;
        break;
      }
      const YAML::Node d = m.Child("data");
      if (d && (!d.IsSequence() || d.size() > 8))
        throw ConfigError(file, key + ".data", Map::Text(d), "is not a list of at most 8 bytes",
                          "a list of 0..8 integers in [0, 255]");
      for (std::size_t b = 0; d && b < d.size(); ++b) {
        long long v = -1;
        try {
          if (d[b].IsScalar()) v = d[b].as<long long>();
        } catch (const YAML::Exception&) {
        }
        if (v < 0 || v > 255)
          throw ConfigError(file, key + ".data[" + std::to_string(b) + "]", Map::Text(d[b]), "is not a byte",
                            "an integer in [0, 255]");
        f.data[b] = static_cast<std::uint8_t>(v);
      }
      f.dlc = static_cast<std::uint8_t>(d ? d.size() : 0);
      break;
    }
    case FaultKind::kCanBusLoad:
      f.value = m.Number("percent", 0.1, 100.0, "a bus load in (0, 100] percent");
      break;
    case FaultKind::kCanErrorFrames:
      f.rate_hz = m.Number("rate_hz", 0.1, 10000.0, "a rate in [0.1, 10000] error frames a second");
      break;
    default:
      break;  // hold, bus-off: no parameters
  }
}

// The topics hil-faultbox's bridge carries from one domain to the other and acts on (docs/scenarios.md,
// "DDS faults"): the plant's signals to the cabinet.
constexpr const char* kBridgedTopics = "hil/sensor_readings";
constexpr const char* kOutOfRangeFields = "depth1..depth4, heel or trim (a field of hil/sensor_readings)";

// A DDS fault (hil-faultbox's bridge, docs/scenarios.md "DDS faults"): its topic and parameters.
void ParseDdsFault(Map& m, FaultSpec& f, const Scenario& s, const std::string& key, const std::string& kind,
                   const std::string& file) {
  f.target = m.String("target");
  if (f.target != kBridgedTopics)
    throw ConfigError(file, key + ".target", f.target, "is not a topic " + kind + " acts on",
                      std::string(kBridgedTopics) + " (the topic the fault box bridges from the plant to the cabinet)");
  if (f.start_s <= 0.0)
    throw ConfigError(file, key + ".at_s", FormatNumber(f.start_s), "is not after the start for " + kind,
                      "a time > 0 s (the nodes' first samples pass the fault box untouched)");
  const bool realtime_only = f.kind == FaultKind::kDdsDelay || f.kind == FaultKind::kDdsStale;
  if (realtime_only && s.mode == ScenarioMode::kLockstep)
    throw ConfigError(
        file, key + ".kind", kind, "needs real time",
        "mode: realtime (in lockstep hil-master takes each step's sensor readings of that step, so a late "
        "or replayed sample would hold the step up, not arrive late)");
  switch (f.kind) {
    case FaultKind::kDdsLoss:
      ParseLoss(m, f, key, kind, file, "samples");
      break;
    case FaultKind::kDdsDelay:
      f.delay_s = m.Number("delay_s", 0.001, 10.0, "a delay in [0.001, 10] s");
      break;
    case FaultKind::kDdsStale:
      f.age_s = m.Number("age_s", 0.1, 10.0, "an age in [0.1, 10] s (the fault box keeps 10 s of samples)");
      break;
    case FaultKind::kDdsOutOfRange: {
      const YAML::Node fn = m.Child("field");
      const std::string field = fn && fn.IsScalar() ? fn.Scalar() : std::string(kMissingValue);
      ParseSignal(field, f);
      if (f.signal != FaultSignal::kDepth && f.signal != FaultSignal::kHeel && f.signal != FaultSignal::kTrim)
        throw ConfigError(file, key + ".field", field, fn ? "is not a field " + kind + " acts on" : "is missing",
                          kOutOfRangeFields);
      f.value = m.Number("value", -1e6, 1e6, "a number in [-1e6, 1e6] (m for a depth, deg for heel and trim)");
      break;
    }
    default:
      break;
  }
}

void ParseFaults(const YAML::Node& list, Scenario& s, const std::string& file) {
  if (!list || list.IsNull()) return;
  if (!list.IsSequence())
    throw ConfigError(file, "faults", Map::Text(list), "is not a list", "a list of faults (docs/scenarios.md)");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string key = "faults[" + std::to_string(i) + "]";
    Map m(list[i], key, file);
    FaultSpec f;
    const std::string kind = m.String("kind");
    bool known = false;
    for (FaultKind k : AllFaultKinds())
      if (kind == FaultKindName(k)) {
        f.kind = k;
        known = true;
      }
    if (!known) throw ConfigError(file, key + ".kind", kind, "is not a fault kind", "one of " + KindList());
    f.start_s = m.Number("at_s", 0.0, 86400.0, "a time in [0, duration_s) s");
    if (f.start_s >= s.duration_s)
      throw ConfigError(file, key + ".at_s", FormatNumber(f.start_s), "is past the scenario's end",
                        "a time in [0, " + FormatNumber(s.duration_s) + ") s (duration_s)");
    if (m.Has("duration_s")) {
      if (f.kind == FaultKind::kCableSnap || f.kind == FaultKind::kBuoyancyChange)
        throw ConfigError(file, key + ".duration_s", Map::Text(m.Child("duration_s")), "is given for " + kind,
                          "no duration: " + kind + " lasts until the end");
      const double d = m.Number("duration_s", 0.0, 86400.0, "a duration in (0, 86400] s");
      if (!(d > 0.0))
        throw ConfigError(file, key + ".duration_s", FormatNumber(d), "is not positive", "a duration > 0 s");
      f.end_s = f.start_s + d;
      if (f.end_s > s.duration_s + 1e-9)
        throw ConfigError(file, key + ".duration_s", FormatNumber(d), "ends past the scenario's end",
                          "at most " + FormatNumber(s.duration_s - f.start_s) + " s (or no duration_s: until the end)");
    }
    const std::string tkey = key + ".target";
    switch (TargetOf(f.kind)) {
      case FaultTarget::kSignal: {
        f.target = m.String("target");
        ParseSignal(f.target, f);
        const bool dropout = f.kind == FaultKind::kSensorDropout;
        if (f.signal == FaultSignal::kNone || (f.signal == FaultSignal::kSensorReadings) != dropout)
          throw ConfigError(file, tkey, f.target, "is not a signal " + kind + " acts on",
                            dropout ? "sensor_readings (the depth meters' and inclinometer's samples)"
                                    : std::string("one of ") + kSignalTargets);
        break;
      }
      case FaultTarget::kWinch:
      case FaultTarget::kCable:
        f.target = m.String("target");
        f.index = WinchIndex(m.Child("target"), tkey, file);
        break;
      case FaultTarget::kPlatform:
        f.target = m.String("target", std::string("platform"));
        if (f.target != "platform") throw ConfigError(file, tkey, f.target, "is not a target of " + kind, "platform");
        break;
      case FaultTarget::kLake:
        f.target = m.String("target", std::string("lake"));
        if (f.target != "lake") throw ConfigError(file, tkey, f.target, "is not a target of " + kind, "lake");
        break;
      case FaultTarget::kBus:
      case FaultTarget::kDds:
      case FaultTarget::kNode:
        break;  // below, each with its own parameters
    }
    if (TargetOf(f.kind) == FaultTarget::kNode) {
      // A node of the cabinet: its process, which hil-rig started (real time only: in lockstep
      // the rig's time stops with a node that stops).
      f.target = m.String("target");
      if (f.target != "master" && f.target != "speed_controller")
        throw ConfigError(file, key + ".target", f.target, "is not a node " + kind + " acts on",
                          "master or speed_controller (a role of the rig file)");
      const bool timed = f.kind != FaultKind::kNodeKill;
      if (timed && std::isinf(f.end_s))
        throw ConfigError(file, key + ".duration_s", std::string(kMissingValue), "is missing",
                          f.kind == FaultKind::kNodeStop ? "how long the node stays stopped, s"
                                                         : "how long the node stays down before it starts again, s");
      if (!timed && m.Has("duration_s"))
        throw ConfigError(file, key + ".duration_s", Map::Text(m.Child("duration_s")), "is given for node_kill",
                          "no duration: a killed node stays dead (node_restart starts it again)");
      if (s.mode == ScenarioMode::kLockstep)
        throw ConfigError(file, key + ".kind", kind, "needs real time",
                          "mode: realtime (in lockstep the rig's time stops with a node that stops)");
      m.Finish();
      CheckOverlap(s, f, key, kind, file);
      s.faults.push_back(f);
      continue;
    }
    if (TargetOf(f.kind) == FaultTarget::kDds) {
      ParseDdsFault(m, f, s, key, kind, file);
      m.Finish();
      CheckOverlap(s, f, key, kind, file);
      s.faults.push_back(f);
      continue;
    }
    if (TargetOf(f.kind) == FaultTarget::kBus) {
      ParseBusFault(m, f, key, kind, file);
      m.Finish();
      CheckOverlap(s, f, key, kind, file);
      s.faults.push_back(f);
      continue;
    }
    const SignalRange r = RangeOf(f.signal);
    const auto signed_range = [&](double lim, const char* unit) {
      return "a number in [-" + FormatNumber(lim) + ", " + FormatNumber(lim) + "] " + unit;
    };
    switch (f.kind) {
      case FaultKind::kSensorBias:
      case FaultKind::kSensorStuck:
        f.value = m.Number("value", -r.max, r.max, signed_range(r.max, r.unit));
        break;
      case FaultKind::kSensorDrift:
        f.rate =
            m.Number("rate", -r.max_rate, r.max_rate, signed_range(r.max_rate, (std::string(r.unit) + "/s").c_str()));
        break;
      case FaultKind::kSensorGain:
        f.factor = m.Number("factor", -10.0, 10.0, "a factor in [-10, 10]");
        break;
      case FaultKind::kSensorNoise:
        f.std_dev = m.Number("std", 0.0, r.max, "a standard deviation in [0, " + FormatNumber(r.max) + "] " + r.unit);
        break;
      case FaultKind::kSensorSpikes:
        f.amplitude = m.Number("amplitude", -r.max, r.max, signed_range(r.max, r.unit));
        f.rate_hz = m.Number("rate_hz", 0.001, 100.0, "a rate in [0.001, 100] Hz");
        break;
      case FaultKind::kValveStuck:
        if (m.Has("value")) {
          f.value = m.Number("value", -10.0, 10.0, "a voltage in [-10, 10] V");
          f.has_value = true;
        }
        break;
      case FaultKind::kValveGain:
        f.factor = m.Number("factor", 0.0, 1.0, "a factor in [0, 1]");
        break;
      case FaultKind::kLeakage:
        f.factor = m.Number("factor", 1.0, 100.0, "a factor in [1, 100]");
        break;
      case FaultKind::kSupplyPressure:
        f.factor = m.Number("factor", 0.0, 1.0, "a factor in [0, 1]");
        break;
      case FaultKind::kAnchorDrag:
        f.rate = m.Number("rate", 0.001, 10.0, "a speed in [0.001, 10] m/min");
        break;
      case FaultKind::kBuoyancyChange:
        f.value = m.Number("value", -50.0, 50.0, "a percentage in [-50, 50] of platform.net_buoyancy_n");
        break;
      case FaultKind::kCurrentGust:
        f.value = m.Number("value", 0.0, 5.0, "a speed in [0, 5] m/s");
        f.direction_deg = m.Number("direction_deg", -180.0, 180.0, "an angle in [-180, 180] deg", 0.0);
        break;
      default:
        break;  // no parameters
    }
    m.Finish();
    CheckOverlap(s, f, key, kind, file);
    s.faults.push_back(f);
  }
}

// --- reactions ------------------------------------------------------------------------------

// One expected reaction (of `reactions`, or of `expect` with a reaction's key), `key` naming it.
ReactionSpec ParseReaction(const YAML::Node& node, const std::string& key, const Scenario& s, const std::string& file) {
  Map m(node, key, file);
  ReactionSpec r;
  const char* kinds[] = {"alarm", "no_alarm", "mission_state", "no_critical_before", "winches_held"};
  int given = 0;
  for (const char* k : kinds) given += m.Has(k) ? 1 : 0;
  if (given != 1)
    throw ConfigError(file, key, Map::Text(node), given ? "names more than one reaction" : "names no reaction",
                      "exactly one of alarm, no_alarm, mission_state, no_critical_before, winches_held");
  const auto alarm_code = [&](const std::string& k) {
    const std::string name = m.String(k);
    for (const AlarmName& a : kAlarmNames)
      if (name == a.name) {
        r.alarm_name = name;
        return a.code;
      }
    throw ConfigError(file, key + "." + k, name, "is not an alarm",
                      "an alarm of idl/hil.idl without ALARM_, in lower case (depth_meter_disagree, ...; docs/icd.md)");
  };
  if (m.Has("alarm")) {
    r.kind = ReactionKind::kAlarm;
    r.alarm = alarm_code("alarm");
  } else if (m.Has("no_alarm")) {
    r.kind = ReactionKind::kNoAlarm;
    r.alarm = alarm_code("no_alarm");
  } else if (m.Has("mission_state")) {
    r.kind = ReactionKind::kMissionState;
    r.state_name = m.String("mission_state");
    bool found = false;
    for (std::size_t k = 0; k < StateNames().size(); ++k)
      if (r.state_name == StateNames()[k]) {
        r.state = static_cast<std::uint8_t>(k);
        found = true;
      }
    if (!found)
      throw ConfigError(file, key + ".mission_state", r.state_name, "is not a mission state",
                        "idle, ready, diving, holding, surfacing, aborted or emergency_stop");
  } else if (m.Has("winches_held")) {
    r.kind = ReactionKind::kWinchesHeld;
    if (!m.Bool("winches_held", false))
      throw ConfigError(file, key + ".winches_held", "false", "asks for nothing", "true");
    r.below_m_per_min = m.Number("below_m_per_min", 0.001, 1.0, "a speed in [0.001, 1] m/min", 0.05);
  } else {
    r.kind = ReactionKind::kNoCriticalBefore;
    if (!m.Bool("no_critical_before", false))
      throw ConfigError(file, key + ".no_critical_before", "false", "asks for nothing", "true");
  }
  const bool timed =
      r.kind == ReactionKind::kAlarm || r.kind == ReactionKind::kMissionState || r.kind == ReactionKind::kWinchesHeld;
  if (timed) r.within_s = m.Number("within_s", 0.0, 86400.0, "a time in [0, 86400] s");
  const bool needs_fault = r.kind != ReactionKind::kNoAlarm;
  if (needs_fault) {
    if (s.faults.empty())
      throw ConfigError(file, key, Map::Text(node), "refers to a fault, but the plan has none",
                        "a faults list before the reactions");
    const double n = m.Number("fault", 0.0, static_cast<double>(s.faults.size() - 1),
                              "a fault index in [0, " + std::to_string(s.faults.size() - 1) + "]", 0.0);
    if (n != std::floor(n))
      throw ConfigError(file, key + ".fault", FormatNumber(n), "is not an integer",
                        "a fault index in [0, " + std::to_string(s.faults.size() - 1) + "]");
    r.fault = static_cast<int>(n);
  }
  m.Finish();
  return r;
}

void ParseReactions(const YAML::Node& list, Scenario& s, const std::string& file) {
  if (!list || list.IsNull()) return;
  if (!list.IsSequence())
    throw ConfigError(file, "reactions", Map::Text(list), "is not a list",
                      "a list of expected reactions (docs/scenarios.md)");
  for (std::size_t i = 0; i < list.size(); ++i)
    s.reactions.push_back(ParseReaction(list[i], "reactions[" + std::to_string(i) + "]", s, file));
}

// --- expectations ---------------------------------------------------------------------------

bool IsReaction(const YAML::Node& n) {
  if (!n.IsMap()) return false;
  for (const char* k : {"alarm", "no_alarm", "mission_state", "no_critical_before", "winches_held"})
    if (n[k]) return true;
  return false;
}

int NameIndex(const std::vector<std::string>& names, const std::string& v, const std::string& key,
              const std::string& file, const std::string& what) {
  for (std::size_t k = 0; k < names.size(); ++k)
    if (names[k] == v) return static_cast<int>(k);
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  throw ConfigError(file, key, v, "is not " + what, "one of " + list);
}

ExpectSpec ParseExpectation(const YAML::Node& node, const std::string& key, double duration_s,
                            const std::string& file) {
  Map m(node, key, file);
  ExpectSpec e;
  const std::string signal = m.String("signal");
  const std::optional<int> slot = config::ParseSignal(signal);
  if (!slot)
    throw ConfigError(file, key + ".signal", signal, "is not a signal",
                      "a signal of docs/scenarios.md, \"Expectations\" (heel_deg, depth_error_m, valve_v.T3, ...)");
  e.slot = *slot;
  int given = 0;
  for (const char* k : {"below", "above", "within"}) given += m.Has(k) ? 1 : 0;
  if (given != 1)
    throw ConfigError(file, key, Map::Text(node), given ? "has more than one bound" : "has no bound",
                      "exactly one of below: X (|value| < X), above: X (value > X), within: [low, high]");
  constexpr double kBig = 1e12;
  if (m.Has("below")) {
    e.condition = ExpectSpec::Condition::kBelow;
    e.hi = m.Number("below", 0.0, kBig, "a magnitude in [0, 1e12]");
  } else if (m.Has("above")) {
    e.condition = ExpectSpec::Condition::kAbove;
    e.lo = m.Number("above", -kBig, kBig, "a number in [-1e12, 1e12]");
  } else {
    e.condition = ExpectSpec::Condition::kWithin;
    const YAML::Node w = m.Child("within");
    constexpr const char* kPair = "[low, high] with low <= high, numbers in [-1e12, 1e12]";
    if (!w.IsSequence() || w.size() != 2)
      throw ConfigError(file, key + ".within", Map::Text(w), "is not a pair", kPair);
    for (std::size_t k = 0; k < 2; ++k) {
      double v;
      if (!w[k].IsScalar() || !YAML::convert<double>::decode(w[k], v) || !std::isfinite(v) || std::abs(v) > kBig)
        throw ConfigError(file, key + ".within", Map::Text(w), "is not a pair of numbers", kPair);
      (k == 0 ? e.lo : e.hi) = v;
    }
    if (e.lo > e.hi) throw ConfigError(file, key + ".within", Map::Text(w), "has low above high", kPair);
  }
  const bool never = m.Bool("never", false);
  const bool eventually = m.Has("eventually_within_s");
  if (never && eventually)
    throw ConfigError(file, key, Map::Text(node), "is both never and eventually",
                      "at most one of never: true, eventually_within_s: T");
  if (never) e.temporal = ExpectSpec::Temporal::kNever;
  if (eventually) {
    e.temporal = ExpectSpec::Temporal::kEventually;
    e.within_s = m.Number("eventually_within_s", 0.0, duration_s, "a time in [0, duration_s] s");
  }
  std::string text;
  const auto add = [&](const std::string& t) { text += (text.empty() ? "" : ", ") + t; };
  if (m.Has("during")) {
    const std::string v = m.String("during");
    e.window.phase = NameIndex(PhaseNames(), v, key + ".during", file, "a phase of the dive profile");
    add("during " + v);
  }
  if (m.Has("while")) {
    const std::string v = m.String("while");
    e.window.state = NameIndex(StateNames(), v, key + ".while", file, "a mission state");
    add("while " + v);
  }
  e.window.from_s = m.Number("from_s", 0.0, duration_s, "a time in [0, duration_s] s", 0.0);
  e.window.to_s = m.Number("to_s", 0.0, duration_s, "a time in [0, duration_s] s", 1e30);
  if (e.window.to_s <= e.window.from_s)
    throw ConfigError(file, key + ".to_s", FormatNumber(e.window.to_s), "is not after from_s",
                      "a time after from_s = " + FormatNumber(e.window.from_s) + " s");
  if (m.Has("from_s")) add("from " + FormatNumber(e.window.from_s) + " s");
  if (m.Has("to_s")) add("to " + FormatNumber(e.window.to_s) + " s");
  e.window_text = text;
  m.Finish();
  return e;
}

// `expect`: signal assertions, and reactions in the same list (each with a reaction's key).
void ParseExpect(const YAML::Node& list, Scenario& s, const std::string& file) {
  if (list && !list.IsNull()) {
    if (!list.IsSequence())
      throw ConfigError(file, "expect", Map::Text(list), "is not a list",
                        "a list of expectations (docs/scenarios.md, \"Expectations\")");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string key = "expect[" + std::to_string(i) + "]";
      if (IsReaction(list[i])) s.reactions.push_back(ParseReaction(list[i], key, s, file));
      else s.expectations.push_back(ParseExpectation(list[i], key, s.duration_s, file));
    }
  }
  // The verdict carries kMaxCriteria: Section II.E's five, then the reactions and expectations.
  const std::size_t checks = s.reactions.size() + s.expectations.size();
  if (checks > kMaxChecks)
    throw ConfigError(file, s.expectations.empty() ? "reactions" : "expect",
                      std::to_string(checks) + " reactions and expectations", "are too many",
                      "at most " + std::to_string(kMaxChecks) + " (the verdict's " + std::to_string(kMaxChecks + 5) +
                          " criteria less Section II.E's 5)");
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
  {
    const YAML::Node tags = top.Child("tags");
    constexpr const char* kTag = "a list of at most 16 distinct tags, each 1..32 of a-z, 0-9, _ and -";
    if (tags && !tags.IsNull()) {
      if (!tags.IsSequence() || tags.size() > kMaxScenarioTags)
        throw ConfigError(file, "tags", Map::Text(tags), tags.IsSequence() ? "has too many tags" : "is not a list",
                          kTag);
      for (std::size_t i = 0; i < tags.size(); ++i) {
        const std::string key = "tags[" + std::to_string(i) + "]";
        const YAML::Node t = tags[i];
        const std::string v = t.IsScalar() ? t.Scalar() : Map::Text(t);
        const bool ok = t.IsScalar() && !v.empty() && v.size() <= 32 && std::all_of(v.begin(), v.end(), [](char ch) {
                          return (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_' || ch == '-';
                        });
        if (!ok) throw ConfigError(file, key, v, "is not a tag", kTag);
        if (std::find(s.tags.begin(), s.tags.end(), v) != s.tags.end())
          throw ConfigError(file, key, v, "is given twice", kTag);
        s.tags.push_back(v);
      }
    }
    const std::string expected = top.String("expected", std::string("pass"));
    if (expected == "fail") s.expected_fail = true;
    else if (expected != "pass")
      throw ConfigError(file, "expected", expected, "is not an expectation",
                        "pass (the default) or fail (with expected_reason)");
    s.expected_reason = top.String("expected_reason", std::string());
    if (s.expected_fail && (s.expected_reason.empty() || s.expected_reason.size() > 200))
      throw ConfigError(file, "expected_reason",
                        s.expected_reason.empty() ? std::string(kMissingValue) : s.expected_reason,
                        s.expected_reason.empty() ? "is missing" : "is too long",
                        "why the scenario is expected to fail, 1..200 characters (expected: fail)");
    if (!s.expected_fail && top.Has("expected_reason"))
      throw ConfigError(file, "expected_reason", s.expected_reason, "is given without expected: fail",
                        "expected_reason only with expected: fail");
    if (!IsPrintableText(s.expected_reason))
      throw ConfigError(file, "expected_reason", s.expected_reason, "is not printable text", kPrintable);
    s.timeout_s = top.Number("timeout_s", 1.0, 86400.0, "a wall time in [1, 86400] s", 0.0);
  }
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
  ParseFaults(top.Child("faults"), s, file);
  ParseReactions(top.Child("reactions"), s, file);
  ParseExpect(top.Child("expect"), s, file);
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
