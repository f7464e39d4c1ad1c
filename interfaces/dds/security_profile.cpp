// The profile half of security.hpp (in hil_dds: no OpenSSL): the rig's identities and the
// <Security> section of a secured Cyclone profile.
#include <stdexcept>

#include "interfaces/dds/security.hpp"

namespace hil::dds {
namespace {

// The topics (docs/icd.md, part 1): every node publishes its health and its alarms, and every
// lockstep participant reads the tick and answers with its done.
constexpr std::string_view kSensors = "hil/sensor_readings", kTruth = "hil/ground_truth",
                           kInstructions = "hil/winch_speed_instructions", kStates = "hil/winch_states",
                           kCommand = "hil/mission_command", kAck = "hil/mission_ack", kStatus = "hil/mission_status",
                           kAlarm = "hil/alarm", kFault = "hil/fault_event", kHealth = "hil/node_health",
                           kBusLoad = "hil/can_bus_load", kTick = "hil/lockstep_tick", kDone = "hil/lockstep_done",
                           kVerdict = "hil/verdict";

std::vector<IdentityAccess> MakeIdentities() {
  return {
      {"simulator",
       "hil-simulator",
       "hil-simulator (the plant, its sensors and its drives)",
       {kSensors, kTruth, kBusLoad, kFault, kTick, kHealth, kAlarm},
       {kDone}},
      {"master",
       "hil-master",
       "hil-master (mission management, layers 1 and 2)",
       {kInstructions, kStatus, kAck, kDone, kHealth, kAlarm},
       {kSensors, kStates, kCommand, kTick}},
      {"speed_controller",
       "hil-speed-controller",
       "hil-speed-controller (layer 3), or a speed controller swapped in for it",
       {kStates, kDone, kHealth, kAlarm},
       {kInstructions, kTick}},
      {"monitor",
       "hil-monitor",
       "hil-monitor (monitoring center, operator panel, recording)",
       {kVerdict, kCommand, kDone, kHealth, kAlarm},
       {kSensors, kTruth, kInstructions, kStates, kCommand, kAck, kStatus, kAlarm, kFault, kHealth, kBusLoad, kTick,
        kVerdict}},
      // The fault box stands in the plant's place on the cabinet's domain: it carries the plant's
      // topics across, and the cabinet's lockstep answers back.
      {"faultbox",
       "hil-faultbox",
       "hil-faultbox (the wire between cabinet and plant)",
       {kSensors, kTruth, kBusLoad, kFault, kTick, kHealth, kAlarm, kDone},
       {kSensors, kTruth, kBusLoad, kFault, kTick, kHealth, kAlarm, kDone}},
      // hil-rig run and test: the scenario's commands and the node faults it acts out; it reads
      // what it judges and reports, and takes part in lockstep's steps.
      {"rig",
       "hil-rig",
       "hil-rig run and hil-rig test (the scenario's operator)",
       {kCommand, kFault, kDone},
       {kHealth, kStatus, kAck, kVerdict, kAlarm, kFault, kTruth, kTick}},
      // hil-rig replay plays a whole recording back: it publishes every topic and reads none.
      // Its key belongs on a replay host, never on a bench.
      {"replay",
       "hil-rig-replay",
       "hil-rig replay (a recording played back)",
       {kSensors, kTruth, kInstructions, kStates, kCommand, kAck, kStatus, kAlarm, kFault, kHealth, kBusLoad, kTick,
        kDone, kVerdict},
       {}},
  };
}

std::string XmlEscape(std::string_view s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

std::string Library(std::string_view lib, std::string_view init, std::string_view fini) {
  const std::string dir(SecurityPluginDir());
  const std::string path = dir.empty() ? std::string(lib) : dir + "/lib" + std::string(lib) + ".so";
  return "<Library path=\"" + XmlEscape(path) + "\" initFunction=\"" + std::string(init) + "\" finalizeFunction=\"" +
         std::string(fini) + "\"/>";
}

std::string Uri(const std::filesystem::path& p) { return XmlEscape("file:" + p.string()); }

}  // namespace

const std::vector<IdentityAccess>& RigIdentities() {
  static const std::vector<IdentityAccess> ids = MakeIdentities();
  return ids;
}

const IdentityAccess* FindIdentity(std::string_view name) {
  for (const IdentityAccess& i : RigIdentities())
    if (i.name == name) return &i;
  return nullptr;
}

SecurityFiles FilesOf(const std::filesystem::path& dir, std::string_view name) {
  const std::filesystem::path d = std::filesystem::absolute(dir).lexically_normal();
  const std::filesystem::path id = d / std::string(name);
  return {d / "identity_ca.pem", d / "permissions_ca.pem", d / "governance.p7s",  d / "crl.pem",
          id / "cert.pem",       id / "key.pem",           id / "permissions.p7s"};
}

std::string SecurityElement(const SecurityFiles& f) {
  std::string x = "<Security>\n";
  x += "      <Authentication>\n        " +
       Library("dds_security_auth", "init_authentication", "finalize_authentication") + "\n";
  x += "        <IdentityCA>" + Uri(f.identity_ca) + "</IdentityCA>\n";
  x += "        <IdentityCertificate>" + Uri(f.certificate) + "</IdentityCertificate>\n";
  x += "        <PrivateKey>" + Uri(f.private_key) + "</PrivateKey>\n";
  x += "        <CRL>" + Uri(f.crl) + "</CRL>\n";
  x += "      </Authentication>\n";
  x += "      <AccessControl>\n        " +
       Library("dds_security_ac", "init_access_control", "finalize_access_control") + "\n";
  x += "        <PermissionsCA>" + Uri(f.permissions_ca) + "</PermissionsCA>\n";
  x += "        <Governance>" + Uri(f.governance) + "</Governance>\n";
  x += "        <Permissions>" + Uri(f.permissions) + "</Permissions>\n";
  x += "      </AccessControl>\n";
  x += "      <Cryptographic>\n        " + Library("dds_security_crypto", "init_crypto", "finalize_crypto") + "\n";
  x += "      </Cryptographic>\n";
  x += "    </Security>";
  return x;
}

std::string WithSecurity(std::string_view profile_xml, std::string_view security) {
  if (profile_xml.find("<Security") != std::string_view::npos)
    throw std::invalid_argument("the Cyclone profile has a <Security> element of its own; dds.security adds one");
  std::string out;
  std::size_t from = 0;
  int domains = 0;
  for (;;) {
    const auto end = profile_xml.find("</Domain>", from);
    if (end == std::string_view::npos) break;
    out.append(profile_xml.substr(from, end - from));
    out += "  ";
    out.append(security);
    out += "\n  </Domain>";
    from = end + std::string_view("</Domain>").size();
    ++domains;
  }
  if (domains == 0)
    throw std::invalid_argument("the Cyclone profile has no <Domain> element to put dds.security's <Security> in");
  out.append(profile_xml.substr(from));
  return out;
}

}  // namespace hil::dds
