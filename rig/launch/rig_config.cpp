#include "rig/launch/rig_config.hpp"

#include <filesystem>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <limits>
#include <set>

#include "config/params_loader.hpp"

namespace hil::config {
std::string_view DefaultRigYaml();
}

namespace hil::rig {
namespace {

using config::ConfigError;

std::string Text(const YAML::Node& v) { return config::YamlText(v); }

// Rejects keys not in `keys`, and a key given twice (yaml-cpp keeps both and `n[k]` finds the
// first: a second `master:` role would be silently ignored).
void OnlyKeys(const YAML::Node& n, const std::string& path, const std::set<std::string>& keys,
              const std::string& file) {
  std::set<std::string> seen;
  for (const auto& kv : n) {
    const std::string k = kv.first.Scalar();
    const std::string dotted = path.empty() ? k : path + "." + k;
    if (keys.count(k) && !seen.insert(k).second)
      throw ConfigError(file, dotted, Text(kv.second), "is given twice", "each key once");
    if (!keys.count(k)) {
      std::string list;
      for (const auto& x : keys) list += (list.empty() ? "" : ", ") + x;
      throw ConfigError(file, dotted, Text(kv.second), "is an unknown key", "one of " + list);
    }
  }
}

std::string Scalar(const YAML::Node& n, const std::string& key, const std::string& file) {
  if (!n || !n.IsScalar() || n.Scalar().empty())
    throw ConfigError(file, key, Text(n), n ? "is not a non-empty string" : "is missing", "a non-empty string");
  return n.Scalar();
}

std::vector<std::string> StringList(const YAML::Node& n, const std::string& key, const std::string& file) {
  std::vector<std::string> out;
  if (!n || n.IsNull()) return out;
  if (!n.IsSequence()) throw ConfigError(file, key, Text(n), "is not a list", "a list of strings");
  for (std::size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar())
      throw ConfigError(file, key + "[" + std::to_string(i) + "]", Text(n[i]), "is not a string", "a string");
    out.push_back(n[i].Scalar());
  }
  return out;
}

// CPU numbers as sched_setaffinity takes them (CPU_SETSIZE = 1024).
std::vector<int> CpuList(const YAML::Node& n, const std::string& key, const std::string& file) {
  std::vector<int> out;
  if (!n || n.IsNull()) return out;
  if (!n.IsSequence()) throw ConfigError(file, key, Text(n), "is not a list", "a list of CPU numbers in [0, 1023]");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string k = key + "[" + std::to_string(i) + "]";
    long v = -1;
    try {
      if (!n[i].IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "");
      v = n[i].as<long>();
    } catch (const YAML::Exception&) {
      throw ConfigError(file, k, Text(n[i]), "is not an integer", "a CPU number in [0, 1023]");
    }
    if (v < 0 || v > 1023) throw ConfigError(file, k, Text(n[i]), "is out of range", "a CPU number in [0, 1023]");
    out.push_back(static_cast<int>(v));
  }
  return out;
}

bool Bool(const YAML::Node& n, const std::string& key, const std::string& file, bool def) {
  if (!n) return def;
  bool b;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b))
    throw ConfigError(file, key, Text(n), "is not a boolean", "true or false");
  return b;
}

double Seconds(const YAML::Node& n, const std::string& key, const std::string& file, double def) {
  if (!n) return def;
  double d;
  try {
    d = n.as<double>();
  } catch (const YAML::Exception&) {
    throw ConfigError(file, key, Text(n), "is not a number", "seconds in [0.1, 3600]");
  }
  if (!(d >= 0.1 && d <= 3600.0)) throw ConfigError(file, key, Text(n), "is out of range", "seconds in [0.1, 3600]");
  return d;
}

}  // namespace

bool IsNodeName(std::string_view s) {
  if (s.empty() || s.size() > 63 || s.front() == '.') return false;
  return std::all_of(s.begin(), s.end(), [](char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' || ch == '-' ||
           ch == '.';
  });
}

const std::vector<std::string>& RoleKeys() {
  static const std::vector<std::string> keys{"name",          "exec",           "args",     "realtime_args", "wrap",
                                             "lockstep_cpus", "lockstep_sched", "external", "lockstep"};
  return keys;
}

RigConfig ParseRigConfig(const std::string& yaml_text, const std::string& file) {
  const YAML::Node root = config::ParseYamlDocument(yaml_text, file);
  if (!root || !root.IsMap())
    throw ConfigError(file, "", Text(root), "is not a mapping", "a rig configuration (docs/operating.md)");
  OnlyKeys(root, "", {"dds", "can", "truth_period_s", "ready_timeout_s", "stop_timeout_s", "roles"}, file);
  RigConfig c;
  c.source = file;
  if (const YAML::Node d = root["dds"]) {
    if (!d.IsMap()) throw ConfigError(file, "dds", Text(d), "is not a mapping", "dds: {profile: ...}");
    OnlyKeys(d, "dds", {"profile", "security"}, file);
    if (d["profile"]) c.dds_profile = Scalar(d["profile"], "dds.profile", file);
    if (d["security"]) {
      c.dds_security = Scalar(d["security"], "dds.security", file);
      std::error_code ec;
      if (c.dds_security.empty() || !std::filesystem::is_directory(c.dds_security, ec))
        throw ConfigError(file, "dds.security", c.dds_security, "is not a directory",
                          "a PKI directory made by hil-rig pki init (docs/operating.md, \"DDS Security\")");
    }
  }
  if (const YAML::Node n = root["can"]) {
    if (n.IsScalar() && n.Scalar().empty()) {
      throw ConfigError(file, "can", "", "is empty", "udp, a URI, or {simulator: URI, controllers: URI}");
    } else if (n.IsScalar() && n.Scalar() == "udp") {
      c.can.kind = "udp";
    } else if (n.IsScalar()) {
      c.can.kind = "uri";
      c.can.simulator_uri = c.can.controllers_uri = n.Scalar();
    } else if (n.IsMap()) {
      OnlyKeys(n, "can", {"simulator", "controllers"}, file);
      c.can.kind = "uri";
      c.can.simulator_uri = Scalar(n["simulator"], "can.simulator", file);
      c.can.controllers_uri = Scalar(n["controllers"], "can.controllers", file);
    } else {
      throw ConfigError(file, "can", Text(n), "is not a CAN wiring",
                        "udp, a URI, or {simulator: URI, controllers: URI}");
    }
  }
  c.ready_timeout_s = Seconds(root["ready_timeout_s"], "ready_timeout_s", file, c.ready_timeout_s);
  if (const YAML::Node t = root["truth_period_s"]) {
    double d = 0;
    try {
      d = t.as<double>();
    } catch (const YAML::Exception&) {
      throw ConfigError(file, "truth_period_s", Text(t), "is not a number",
                        "seconds in [0.005, 1], a multiple of the SYNC period");
    }
    if (!(d >= 0.005 && d <= 1.0))
      throw ConfigError(file, "truth_period_s", Text(t), "is out of range",
                        "seconds in [0.005, 1], a multiple of the SYNC period");
    c.truth_period_s = d;
  }
  c.stop_timeout_s = Seconds(root["stop_timeout_s"], "stop_timeout_s", file, c.stop_timeout_s);
  const YAML::Node roles = root["roles"];
  if (!roles || !roles.IsMap())
    throw ConfigError(file, "roles", Text(roles), roles ? "is not a mapping" : "is missing", "the four roles");
  static const std::vector<std::string> kRoles{"simulator", "master", "speed_controller", "monitor", "faultbox"};
  OnlyKeys(roles, "roles", {kRoles.begin(), kRoles.end()}, file);
  for (const std::string& r : kRoles) {
    const std::string key = "roles." + r;
    const YAML::Node n = roles[r];
    const bool optional = r == "faultbox";
    if (!n && optional) continue;
    if (!n)
      throw ConfigError(file, key, std::string(config::kMissingValue), "is missing",
                        "every role: simulator, master, speed_controller, monitor (faultbox: optional)");
    if (!n.IsMap()) throw ConfigError(file, key, Text(n), "is not a mapping", "{exec: ..., args: [...]}");
    OnlyKeys(n, key, {RoleKeys().begin(), RoleKeys().end()}, file);
    RoleConfig rc;
    rc.role = r;
    rc.name = n["name"] ? Scalar(n["name"], key + ".name", file)
                        : "hil-" + (r == "speed_controller" ? std::string("speed-controller") : r);
    rc.external = Bool(n["external"], key + ".external", file, false);
    if (!rc.external) rc.exec = Scalar(n["exec"], key + ".exec", file);
    rc.args = StringList(n["args"], key + ".args", file);
    rc.realtime_args = StringList(n["realtime_args"], key + ".realtime_args", file);
    rc.wrap = StringList(n["wrap"], key + ".wrap", file);
    rc.lockstep_cpus = CpuList(n["lockstep_cpus"], key + ".lockstep_cpus", file);
    rc.lockstep = Bool(n["lockstep"], key + ".lockstep", file, !rc.external);
    if (const YAML::Node s = n["lockstep_sched"]) {
      const std::string v = s.IsScalar() ? s.Scalar() : Text(s);
      if (!s.IsScalar() || (v != "normal" && v != "batch"))
        throw ConfigError(file, key + ".lockstep_sched", v, "is not a scheduling policy", "normal or batch");
      rc.lockstep_batch = v == "batch";
    }
    if (rc.name.size() > 63) throw ConfigError(file, key + ".name", rc.name, "is too long", "at most 63 characters");
    if (!IsNodeName(rc.name)) throw ConfigError(file, key + ".name", rc.name, "is not a node name", kNodeNameForm);
    for (const RoleConfig& other : c.roles)
      if (other.name == rc.name)
        throw ConfigError(file, key + ".name", rc.name, "is the name of roles." + other.role + " too",
                          "a name of its own for every role (it is the node's health key, lockstep participant "
                          "name and log file)");
    if (optional) {
      if (rc.external)
        throw ConfigError(file, key + ".external", "true", "is not allowed", "false: hil-rig starts the fault box");
      rc.lockstep = false;  // it forwards frames; it takes no step
      c.faultbox = rc;
      continue;
    }
    c.roles.push_back(rc);
  }
  if (!FindRole(c, "simulator")->lockstep)
    throw ConfigError(file, "roles.simulator.lockstep", "false", "is not allowed",
                      "true: the simulator is the lockstep time master");
  return c;
}

RigConfig LoadRigConfig(const std::string& path) { return ParseRigConfig(config::ReadTextFile(path), path); }

RigConfig DefaultRigConfig() { return ParseRigConfig(std::string(config::DefaultRigYaml()), "built-in rig.yaml"); }

const RoleConfig* FindRole(const RigConfig& c, const std::string& role) {
  for (const RoleConfig& r : c.roles)
    if (r.role == role) return &r;
  return nullptr;
}

void ShiftLockstepCpus(RigConfig& c, int slot) {
  if (slot <= 0) return;
  int lo = std::numeric_limits<int>::max(), hi = -1;
  for (const RoleConfig& r : c.roles)
    for (const int cpu : r.lockstep_cpus) {
      lo = std::min(lo, cpu);
      hi = std::max(hi, cpu);
    }
  if (hi < 0) return;  // nothing pinned
  const int width = hi - lo + 1;
  for (RoleConfig& r : c.roles)
    for (int& cpu : r.lockstep_cpus) cpu += slot * width;
}

}  // namespace hil::rig
