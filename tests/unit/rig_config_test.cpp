// Unit tests of rig/launch/rig_config: the built-in rig.yaml, every form of the `can` key,
// external roles, wrap, lockstep_cpus, and the rejected configurations with the key they name.
#include "rig/launch/rig_config.hpp"

#include <gtest/gtest.h>
#include <fstream>
#include <sstream>

#include <algorithm>
#include <string>
#include <vector>

#include "config/params_loader.hpp"

namespace hil::rig {
namespace {

constexpr const char* kFile = "rig-test.yaml";

// The four roles with just an exec each; `extra` goes before `roles:`, `role_extra` is appended
// to the master's mapping.
std::string Config(const std::string& extra = "", const std::string& master_extra = "") {
  return extra +
         "roles:\n"
         "  simulator: {exec: sim}\n"
         "  master: {exec: mst" +
         master_extra +
         "}\n"
         "  speed_controller: {exec: spd}\n"
         "  monitor: {exec: mon}\n";
}

config::ConfigError ErrorOf(const std::string& text) {
  try {
    ParseRigConfig(text, kFile);
  } catch (const config::ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return config::ConfigError("", "", "", "no error", "");
}

TEST(RigConfig, DefaultHasTheFourRolesInStartOrder) {
  const RigConfig c = DefaultRigConfig();
  ASSERT_EQ(c.roles.size(), 4u);
  const char* roles[] = {"simulator", "master", "speed_controller", "monitor"};
  const char* names[] = {"hil-simulator", "hil-master", "hil-speed-controller", "hil-monitor"};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(c.roles[i].role, roles[i]);
    EXPECT_EQ(c.roles[i].name, names[i]);
    EXPECT_EQ(c.roles[i].exec, names[i]);
    EXPECT_FALSE(c.roles[i].external) << roles[i];
    EXPECT_TRUE(c.roles[i].lockstep) << roles[i];
    EXPECT_TRUE(c.roles[i].wrap.empty()) << roles[i];
    EXPECT_FALSE(c.roles[i].args.empty()) << roles[i];
    EXPECT_EQ(FindRole(c, roles[i]), &c.roles[i]);
  }
  EXPECT_EQ(c.dds_profile, "loopback");
  EXPECT_EQ(c.can.kind, "udp");
  EXPECT_DOUBLE_EQ(c.truth_period_s, 0.1);
  EXPECT_DOUBLE_EQ(c.ready_timeout_s, 30.0);
  EXPECT_DOUBLE_EQ(c.stop_timeout_s, 5.0);
  EXPECT_EQ(c.source, "built-in rig.yaml");
  EXPECT_EQ(FindRole(c, "nobody"), nullptr);
  // The placeholders reach the simulator's arguments unreplaced.
  const auto& a = c.roles[0].args;
  EXPECT_NE(std::find(a.begin(), a.end(), "{participants}"), a.end());
}

// roles.faultbox: optional, never a lockstep participant, never external.
TEST(RigConfig, TheFaultBoxIsAnOptionalRoleOfItsOwn) {
  const RigConfig d = DefaultRigConfig();
  ASSERT_TRUE(d.faultbox.has_value()) << "the built-in rig has one";
  EXPECT_EQ(d.faultbox->name, "hil-faultbox");
  EXPECT_EQ(d.faultbox->exec, "hil-faultbox");
  EXPECT_FALSE(d.faultbox->lockstep);
  const auto& a = d.faultbox->args;
  EXPECT_NE(std::find(a.begin(), a.end(), "{can_plant}"), a.end());
  EXPECT_NE(std::find(a.begin(), a.end(), "{can_cabinet}"), a.end());
  EXPECT_EQ(FindRole(d, "faultbox"), nullptr) << "not among the roles that step";
  EXPECT_FALSE(ParseRigConfig(Config(), kFile).faultbox.has_value());
  EXPECT_EQ(ErrorOf(Config() + "  faultbox: {exec: fb, external: true}\n").key(), "roles.faultbox.external");
  EXPECT_EQ(ErrorOf(Config() + "  faultbox: {exec: fb, name: hil-master}\n").key(), "roles.faultbox.name");
}

TEST(RigConfig, MinimalConfigTakesTheDefaults) {
  const RigConfig c = ParseRigConfig(Config(), kFile);
  EXPECT_EQ(c.source, kFile);
  EXPECT_EQ(c.dds_profile, "loopback");
  EXPECT_EQ(c.can.kind, "udp");
  EXPECT_TRUE(c.can.simulator_uri.empty());
  EXPECT_DOUBLE_EQ(c.truth_period_s, 0.1);
  EXPECT_DOUBLE_EQ(c.ready_timeout_s, 30.0);
  EXPECT_DOUBLE_EQ(c.stop_timeout_s, 5.0);
  ASSERT_EQ(c.roles.size(), 4u);
  EXPECT_EQ(c.roles[1].name, "hil-master");
  EXPECT_EQ(c.roles[1].exec, "mst");
  EXPECT_TRUE(c.roles[1].args.empty());
  EXPECT_EQ(c.roles[2].name, "hil-speed-controller");
}

TEST(RigConfig, RolesInAnyFileOrderComeOutInStartOrder) {
  const RigConfig c = ParseRigConfig(
      "roles:\n  monitor: {exec: mon}\n  speed_controller: {exec: spd}\n  master: {exec: mst}\n"
      "  simulator: {exec: sim}\n",
      kFile);
  ASSERT_EQ(c.roles.size(), 4u);
  EXPECT_EQ(c.roles[0].role, "simulator");
  EXPECT_EQ(c.roles[1].role, "master");
  EXPECT_EQ(c.roles[2].role, "speed_controller");
  EXPECT_EQ(c.roles[3].role, "monitor");
}

TEST(RigConfig, EveryTopLevelKey) {
  const RigConfig c =
      ParseRigConfig(Config("dds: {profile: multihost}\ncan: udp\ntruth_period_s: 0.02\nready_timeout_s: 12.5\n"
                            "stop_timeout_s: 0.5\n"),
                     kFile);
  EXPECT_EQ(c.dds_profile, "multihost");
  EXPECT_DOUBLE_EQ(c.truth_period_s, 0.02);
  EXPECT_DOUBLE_EQ(c.ready_timeout_s, 12.5);
  EXPECT_DOUBLE_EQ(c.stop_timeout_s, 0.5);
}

TEST(RigConfig, CanUdp) {
  const RigConfig c = ParseRigConfig(Config("can: udp\n"), kFile);
  EXPECT_EQ(c.can.kind, "udp");
  EXPECT_TRUE(c.can.simulator_uri.empty());
  EXPECT_TRUE(c.can.controllers_uri.empty());
}

TEST(RigConfig, CanOneUriForBothSides) {
  const RigConfig c = ParseRigConfig(Config("can: socketcan://vcan0\n"), kFile);
  EXPECT_EQ(c.can.kind, "uri");
  EXPECT_EQ(c.can.simulator_uri, "socketcan://vcan0");
  EXPECT_EQ(c.can.controllers_uri, "socketcan://vcan0");
}

TEST(RigConfig, CanOneUriPerSide) {
  const RigConfig c = ParseRigConfig(
      Config("can: {simulator: 'udp://7@127.0.0.1:20000', controllers: 'udp://8@127.0.0.1:20001'}\n"), kFile);
  EXPECT_EQ(c.can.kind, "uri");
  EXPECT_EQ(c.can.simulator_uri, "udp://7@127.0.0.1:20000");
  EXPECT_EQ(c.can.controllers_uri, "udp://8@127.0.0.1:20001");
}

TEST(RigConfig, ExternalRoleNeedsNoExecAndIsNotInLockstep) {
  const RigConfig c = ParseRigConfig(
      "roles:\n  simulator: {exec: sim}\n  master: {external: true, name: far-master}\n"
      "  speed_controller: {exec: spd}\n  monitor: {exec: mon}\n",
      kFile);
  const RoleConfig* m = FindRole(c, "master");
  ASSERT_NE(m, nullptr);
  EXPECT_TRUE(m->external);
  EXPECT_TRUE(m->exec.empty());
  EXPECT_FALSE(m->lockstep);
  EXPECT_EQ(m->name, "far-master");
  // An external role may still take part in lockstep if it says so.
  const RigConfig l = ParseRigConfig(
      "roles:\n  simulator: {exec: sim}\n  master: {external: true, lockstep: true}\n"
      "  speed_controller: {exec: spd}\n  monitor: {exec: mon, lockstep: false}\n",
      kFile);
  EXPECT_TRUE(FindRole(l, "master")->lockstep);
  EXPECT_EQ(FindRole(l, "master")->name, "hil-master");
  EXPECT_FALSE(FindRole(l, "monitor")->lockstep);
  EXPECT_FALSE(FindRole(l, "monitor")->external);
}

TEST(RigConfig, WrapAndArgs) {
  const RigConfig c = ParseRigConfig(Config("", ", wrap: [ip, netns, exec, hostA], args: [--name, '{name}']"), kFile);
  const RoleConfig* m = FindRole(c, "master");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->wrap, (std::vector<std::string>{"ip", "netns", "exec", "hostA"}));
  EXPECT_EQ(m->args, (std::vector<std::string>{"--name", "{name}"}));
  EXPECT_TRUE(FindRole(c, "simulator")->wrap.empty());
}

TEST(RigConfig, LockstepCpusPinARole) {
  const RigConfig c = ParseRigConfig(Config("", ", lockstep_cpus: [1, 0]"), kFile);
  EXPECT_EQ(FindRole(c, "master")->lockstep_cpus, (std::vector<int>{1, 0}));
  EXPECT_TRUE(FindRole(c, "simulator")->lockstep_cpus.empty());
  // The built-in file pins the simulator with hil-master and the speed controller with the
  // monitor (rig/rig.yaml explains why).
  const RigConfig d = DefaultRigConfig();
  EXPECT_EQ(FindRole(d, "simulator")->lockstep_cpus, std::vector<int>{0});
  EXPECT_EQ(FindRole(d, "master")->lockstep_cpus, std::vector<int>{0});
  EXPECT_EQ(FindRole(d, "speed_controller")->lockstep_cpus, std::vector<int>{1});
  EXPECT_EQ(FindRole(d, "monitor")->lockstep_cpus, std::vector<int>{1});
}

TEST(RigConfig, LockstepSchedChoosesBatchPerRole) {
  const RigConfig c = ParseRigConfig(Config("", ", lockstep_sched: batch"), kFile);
  EXPECT_TRUE(FindRole(c, "master")->lockstep_batch);
  EXPECT_FALSE(FindRole(c, "simulator")->lockstep_batch);  // not given: normal
  EXPECT_FALSE(FindRole(ParseRigConfig(Config("", ", lockstep_sched: normal"), kFile), "master")->lockstep_batch);
  // The built-in file starts every role under SCHED_BATCH in lockstep (rig/rig.yaml says why).
  const RigConfig d = DefaultRigConfig();
  for (const RoleConfig& r : d.roles) EXPECT_TRUE(r.lockstep_batch) << r.role;
}

TEST(RigConfig, RealtimeArgsArePerRoleAndTheBuiltInFileGivesEveryNodeAFifoPriority) {
  const RigConfig c = ParseRigConfig(Config("", ", realtime_args: [--rt-priority, '50']"), kFile);
  EXPECT_EQ(FindRole(c, "master")->realtime_args, (std::vector<std::string>{"--rt-priority", "50"}));
  EXPECT_TRUE(FindRole(c, "simulator")->realtime_args.empty());
  // The built-in file: every node its SCHED_FIFO priority in real time, the plant's loop highest.
  const RigConfig d = DefaultRigConfig();
  for (const RoleConfig& r : d.roles) {
    ASSERT_EQ(r.realtime_args.size(), 2u) << r.role;
    EXPECT_EQ(r.realtime_args[0], "--rt-priority") << r.role;
  }
  EXPECT_EQ(FindRole(d, "simulator")->realtime_args[1], "80");
}

// docs/operating.md, "The rig file", explains every key a role may have (as `key` or `key:`),
// so a key added to the parser without its documentation fails here.
TEST(RigConfig, TheOperatingGuideDocumentsEveryRoleKey) {
  std::ifstream f(HIL_OPERATING_MD_PATH);
  ASSERT_TRUE(f) << HIL_OPERATING_MD_PATH;
  std::stringstream text;
  text << f.rdbuf();
  const std::string doc = text.str();
  const std::size_t from = doc.find("## The rig file");
  ASSERT_NE(from, std::string::npos) << "no section 'The rig file'";
  const std::size_t to = doc.find("\n## ", from + 1);
  const std::string section = doc.substr(from, to == std::string::npos ? std::string::npos : to - from);
  for (const std::string& key : RoleKeys())
    EXPECT_TRUE(section.find("`" + key + "`") != std::string::npos ||
                section.find("`" + key + ":") != std::string::npos)
        << "docs/operating.md, 'The rig file', does not explain roles.X." << key;
}

TEST(RigConfig, ACpuSlotMovesThePinningByTheWidthOfTheRigsCpuSet) {
  RigConfig d = DefaultRigConfig();  // CPUs 0 and 1: width 2
  ShiftLockstepCpus(d, 0);
  EXPECT_EQ(FindRole(d, "simulator")->lockstep_cpus, std::vector<int>{0});
  ShiftLockstepCpus(d, 3);
  EXPECT_EQ(FindRole(d, "simulator")->lockstep_cpus, std::vector<int>{6});
  EXPECT_EQ(FindRole(d, "master")->lockstep_cpus, std::vector<int>{6});
  EXPECT_EQ(FindRole(d, "speed_controller")->lockstep_cpus, std::vector<int>{7});
  EXPECT_EQ(FindRole(d, "monitor")->lockstep_cpus, std::vector<int>{7});
  // The width spans every role: [2, 5] on one role alone makes it 4.
  RigConfig c = ParseRigConfig(Config("", ", lockstep_cpus: [5, 2]"), kFile);
  ShiftLockstepCpus(c, 1);
  EXPECT_EQ(FindRole(c, "master")->lockstep_cpus, (std::vector<int>{9, 6}));
  EXPECT_TRUE(FindRole(c, "simulator")->lockstep_cpus.empty());
  // Nothing pinned: nothing to move.
  RigConfig none = ParseRigConfig(Config("", ""), kFile);
  ShiftLockstepCpus(none, 2);
  for (const RoleConfig& r : none.roles) EXPECT_TRUE(r.lockstep_cpus.empty()) << r.role;
}

TEST(RigConfig, BoundsOfThePeriods) {
  EXPECT_NO_THROW(ParseRigConfig(Config("truth_period_s: 0.005\nready_timeout_s: 0.1\nstop_timeout_s: 3600\n"), kFile));
  EXPECT_NO_THROW(ParseRigConfig(Config("truth_period_s: 1\n"), kFile));
}

TEST(RigConfigErrors, UnknownTopLevelKeyMessage) {
  const config::ConfigError e = ErrorOf(Config("colour: red\n"));
  EXPECT_STREQ(e.what(),
               "rig-test.yaml: key 'colour': value 'red' is an unknown key; expected one of can, dds, "
               "ready_timeout_s, roles, stop_timeout_s, truth_period_s");
}

TEST(RigConfigErrors, SimulatorOutOfLockstepMessage) {
  const config::ConfigError e = ErrorOf(
      "roles:\n  simulator: {exec: sim, lockstep: false}\n  master: {exec: mst}\n"
      "  speed_controller: {exec: spd}\n  monitor: {exec: mon}\n");
  EXPECT_STREQ(e.what(),
               "rig-test.yaml: key 'roles.simulator.lockstep': value 'false' is not allowed; expected true: "
               "the simulator is the lockstep time master");
}

TEST(RigConfigErrors, ExternalSimulatorIsRejectedUnlessInLockstep) {
  // external defaults lockstep to false, which the simulator may not be.
  const config::ConfigError e = ErrorOf(
      "roles:\n  simulator: {external: true}\n  master: {exec: mst}\n"
      "  speed_controller: {exec: spd}\n  monitor: {exec: mon}\n");
  EXPECT_EQ(e.key(), "roles.simulator.lockstep");
  EXPECT_NO_THROW(
      ParseRigConfig("roles:\n  simulator: {external: true, lockstep: true}\n  master: {exec: mst}\n"
                     "  speed_controller: {exec: spd}\n  monitor: {exec: mon}\n",
                     kFile));
}

struct BadRig {
  const char* label;
  std::string text;
  std::string key, value, problem;
};
void PrintTo(const BadRig& c, std::ostream* os) { *os << c.label; }

class RigConfigBadInput : public ::testing::TestWithParam<BadRig> {};

TEST_P(RigConfigBadInput, IsRejectedNamingKeyAndValue) {
  const BadRig& c = GetParam();
  const config::ConfigError e = ErrorOf(c.text);
  EXPECT_EQ(e.file(), kFile);
  EXPECT_EQ(e.key(), c.key) << e.what();
  EXPECT_EQ(e.value(), c.value) << e.what();
  EXPECT_EQ(e.problem(), c.problem) << e.what();
  EXPECT_FALSE(e.expected().empty());
  EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
}

const std::string kSim = "  simulator: {exec: sim}\n";
const std::string kMst = "  master: {exec: mst}\n";
const std::string kSpd = "  speed_controller: {exec: spd}\n";
const std::string kMon = "  monitor: {exec: mon}\n";

INSTANTIATE_TEST_SUITE_P(
    All, RigConfigBadInput,
    ::testing::Values(
        BadRig{"unknown_role", Config() + "  logger: {exec: log}\n", "roles.logger", "{exec: log}",
               "is an unknown key"},
        BadRig{"missing_role", "roles:\n" + kSim + kMst + kMon, "roles.speed_controller", "<missing>", "is missing"},
        BadRig{"missing_roles", "can: udp\n", "roles", "<missing>", "is missing"},
        BadRig{"roles_not_a_map", "roles: [simulator]\n", "roles", "[simulator]", "is not a mapping"},
        BadRig{"role_not_a_map", "roles:\n" + kSim + "  master: hil-master\n" + kSpd + kMon, "roles.master",
               "hil-master", "is not a mapping"},
        BadRig{"role_without_exec", "roles:\n" + kSim + "  master: {name: m}\n" + kSpd + kMon, "roles.master.exec",
               "<missing>", "is missing"},
        BadRig{"role_with_empty_exec", "roles:\n" + kSim + "  master: {exec: ''}\n" + kSpd + kMon, "roles.master.exec",
               "", "is not a non-empty string"},
        BadRig{"role_exec_list", "roles:\n" + kSim + "  master: {exec: [a, b]}\n" + kSpd + kMon, "roles.master.exec",
               "[a, b]", "is not a non-empty string"},
        BadRig{"unknown_role_key", Config("", ", restart: always"), "roles.master.restart", "always",
               "is an unknown key"},
        BadRig{"external_not_bool", Config("", ", external: sometimes"), "roles.master.external", "sometimes",
               "is not a boolean"},
        BadRig{"lockstep_not_bool", Config("", ", lockstep: 2"), "roles.master.lockstep", "2", "is not a boolean"},
        BadRig{"args_not_a_list", Config("", ", args: --verbose"), "roles.master.args", "--verbose", "is not a list"},
        BadRig{"args_nested_list", Config("", ", args: [a, [b]]"), "roles.master.args[1]", "[b]", "is not a string"},
        BadRig{"wrap_not_a_list", Config("", ", wrap: sudo"), "roles.master.wrap", "sudo", "is not a list"},
        BadRig{"cpus_not_a_list", Config("", ", lockstep_cpus: 0"), "roles.master.lockstep_cpus", "0", "is not a list"},
        BadRig{"cpus_negative", Config("", ", lockstep_cpus: [0, -1]"), "roles.master.lockstep_cpus[1]", "-1",
               "is out of range"},
        BadRig{"cpus_too_big", Config("", ", lockstep_cpus: [1024]"), "roles.master.lockstep_cpus[0]", "1024",
               "is out of range"},
        BadRig{"realtime_args_scalar", Config("", ", realtime_args: --rt-priority"), "roles.master.realtime_args",
               "--rt-priority", "is not a list"},
        BadRig{"sched_unknown", Config("", ", lockstep_sched: fifo"), "roles.master.lockstep_sched", "fifo",
               "is not a scheduling policy"},
        BadRig{"sched_list", Config("", ", lockstep_sched: [batch]"), "roles.master.lockstep_sched", "[batch]",
               "is not a scheduling policy"},
        BadRig{"sched_capitals", Config("", ", lockstep_sched: BATCH"), "roles.master.lockstep_sched", "BATCH",
               "is not a scheduling policy"},
        BadRig{"cpus_text", Config("", ", lockstep_cpus: [first]"), "roles.master.lockstep_cpus[0]", "first",
               "is not an integer"},
        BadRig{"cpus_fraction", Config("", ", lockstep_cpus: [0.5]"), "roles.master.lockstep_cpus[0]", "0.5",
               "is not an integer"},
        BadRig{"cpus_nested", Config("", ", lockstep_cpus: [[0]]"), "roles.master.lockstep_cpus[0]", "[0]",
               "is not an integer"},
        BadRig{"name_too_long", Config("", ", name: " + std::string(64, 'x')), "roles.master.name",
               std::string(64, 'x'), "is too long"},
        BadRig{"name_empty", Config("", ", name: ''"), "roles.master.name", "", "is not a non-empty string"},
        BadRig{"simulator_lockstep_false", "roles:\n  simulator: {exec: sim, lockstep: false}\n" + kMst + kSpd + kMon,
               "roles.simulator.lockstep", "false", "is not allowed"},
        BadRig{"truth_period_zero", Config("truth_period_s: 0\n"), "truth_period_s", "0", "is out of range"},
        BadRig{"truth_period_small", Config("truth_period_s: 0.001\n"), "truth_period_s", "0.001", "is out of range"},
        BadRig{"truth_period_big", Config("truth_period_s: 2\n"), "truth_period_s", "2", "is out of range"},
        BadRig{"truth_period_nan", Config("truth_period_s: .nan\n"), "truth_period_s", ".nan", "is out of range"},
        BadRig{"truth_period_text", Config("truth_period_s: fast\n"), "truth_period_s", "fast", "is not a number"},
        BadRig{"ready_timeout_zero", Config("ready_timeout_s: 0\n"), "ready_timeout_s", "0", "is out of range"},
        BadRig{"ready_timeout_negative", Config("ready_timeout_s: -5\n"), "ready_timeout_s", "-5", "is out of range"},
        BadRig{"ready_timeout_big", Config("ready_timeout_s: 3601\n"), "ready_timeout_s", "3601", "is out of range"},
        BadRig{"ready_timeout_text", Config("ready_timeout_s: soon\n"), "ready_timeout_s", "soon", "is not a number"},
        BadRig{"ready_timeout_list", Config("ready_timeout_s: [30]\n"), "ready_timeout_s", "[30]", "is not a number"},
        BadRig{"stop_timeout_inf", Config("stop_timeout_s: .inf\n"), "stop_timeout_s", ".inf", "is out of range"},
        BadRig{"dds_not_a_map", Config("dds: loopback\n"), "dds", "loopback", "is not a mapping"},
        BadRig{"dds_unknown_key", Config("dds: {profile: loopback, domain: 3}\n"), "dds.domain", "3",
               "is an unknown key"},
        BadRig{"dds_empty_profile", Config("dds: {profile: ''}\n"), "dds.profile", "", "is not a non-empty string"},
        BadRig{"can_list", Config("can: [udp]\n"), "can", "[udp]", "is not a CAN wiring"},
        BadRig{"can_unknown_side", Config("can: {simulator: a, controller: b}\n"), "can.controller", "b",
               "is an unknown key"},
        BadRig{"can_missing_side", Config("can: {simulator: socketcan://vcan0}\n"), "can.controllers", "<missing>",
               "is missing"},
        BadRig{"root_not_a_map", "[roles]\n", "", "[roles]", "is not a mapping"},
        // A key given twice: yaml-cpp keeps both and the first won (a second master ignored).
        BadRig{"role_twice", Config() + "  master: {exec: other-master}\n", "roles.master", "{exec: other-master}",
               "is given twice"},
        BadRig{"role_key_twice", Config("", ", exec: other"), "roles.master.exec", "other", "is given twice"},
        BadRig{"top_key_twice", Config("stop_timeout_s: 5\nstop_timeout_s: 1\n"), "stop_timeout_s", "1",
               "is given twice"},
        BadRig{"dds_key_twice", Config("dds: {profile: loopback, profile: multihost}\n"), "dds.profile", "multihost",
               "is given twice"},
        // A node name is its log file's name under --out: no path in it.
        BadRig{"name_with_path", Config("", ", name: ../escaped"), "roles.master.name", "../escaped",
               "is not a node name"},
        BadRig{"name_with_slash", Config("", ", name: logs/x"), "roles.master.name", "logs/x", "is not a node name"},
        BadRig{"name_dot", Config("", ", name: ."), "roles.master.name", ".", "is not a node name"},
        BadRig{"name_space", Config("", ", name: 'my master'"), "roles.master.name", "my master", "is not a node name"},
        // Two roles of one name would wait for each other's health and lockstep reports forever.
        BadRig{"name_of_another_role", Config("", ", name: hil-simulator"), "roles.master.name", "hil-simulator",
               "is the name of roles.simulator too"}));

TEST(RigConfig, NodeNamesAreWhatALogFileCanBeNamed) {
  EXPECT_TRUE(IsNodeName("hil-master"));
  EXPECT_TRUE(IsNodeName("cabinet_2.speed"));
  EXPECT_FALSE(IsNodeName(""));
  EXPECT_FALSE(IsNodeName(".."));
  EXPECT_FALSE(IsNodeName(".hidden"));
  EXPECT_FALSE(IsNodeName("a/b"));
  EXPECT_FALSE(IsNodeName(std::string("a\0b", 3)));
  EXPECT_FALSE(IsNodeName(std::string(64, 'x')));
  EXPECT_TRUE(IsNodeName(std::string(63, 'x')));
}

TEST(RigConfigErrors, MalformedYaml) {
  const config::ConfigError e = ErrorOf("truth_period_s: 0.1\nroles: {simulator: [\n");
  EXPECT_EQ(e.key(), "");
  EXPECT_EQ(e.problem().rfind("is not valid YAML (", 0), 0u) << e.what();
  EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
}

TEST(RigConfigErrors, LoadOfAMissingFileNamesIt) {
  try {
    LoadRigConfig("/nonexistent/rig.yaml");
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/rig.yaml");
  }
}

// Was a bug (fixed): `can: ''` is accepted as a URI wiring with empty simulator and controller URIs; the
// mapping form rejects an empty URI ("is not a non-empty string"), the scalar form does not, so
// the error only shows up when a node fails to open CAN "".
TEST(RigConfigErrors, EmptyCanUriIsRejected) {
  try {
    const RigConfig c = ParseRigConfig(Config("can: ''\n"), kFile);
    ADD_FAILURE() << "accepted: kind '" << c.can.kind << "', simulator_uri '" << c.can.simulator_uri << "'";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.key(), "can");
  }
}

}  // namespace
}  // namespace hil::rig
