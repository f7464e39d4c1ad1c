// DDS Security's pieces (interfaces/dds/security.hpp, rig/security/pki.hpp): the identities'
// permissions, the secured profile, the PKI made with openssl, and the checks that refuse a bad
// file before Cyclone does.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "interfaces/dds/config.hpp"
#include "interfaces/dds/security.hpp"
#include "interfaces/dds/topics.hpp"
#include "interfaces/time/clock.hpp"
#include "rig/security/pki.hpp"

namespace {

using namespace hil;
namespace fs = std::filesystem;
using std::chrono::hours;
using Clock = std::chrono::system_clock;

bool Has(const std::vector<std::string_view>& v, std::string_view t) {
  return std::find(v.begin(), v.end(), t) != v.end();
}

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void Write(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::trunc);
  out << text;
}

// The wall clock now, as the PKI's documents and certificates count time.
Clock::time_point WallNow() {
  return Clock::time_point(std::chrono::duration_cast<Clock::duration>(time::WallClock{}.Now()));
}

// `t` as the documents write it (UTC).
std::string XmlTime(Clock::time_point t) {
  const std::time_t tt = Clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

// The message CheckSecurityFiles throws, or "" when it accepts.
std::string CheckMessage(const dds::SecurityFiles& f, Clock::time_point now) {
  try {
    dds::CheckSecurityFiles(f, now);
    return "";
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
}

TEST(RigIdentities, OnlyTheMonitorAndTheRigCommandOnlyThePlantPublishesSensorsOnlyTheMasterInstructs) {
  std::vector<std::string> commanders, sensor_publishers, instructors;
  for (const dds::IdentityAccess& i : dds::RigIdentities()) {
    if (Has(i.publish, dds::TopicTraits<hil_MissionCommand>::kName)) commanders.emplace_back(i.name);
    if (Has(i.publish, dds::TopicTraits<hil_SensorReadings>::kName)) sensor_publishers.emplace_back(i.name);
    if (Has(i.publish, dds::TopicTraits<hil_WinchSpeedInstructions>::kName)) instructors.emplace_back(i.name);
  }
  EXPECT_EQ(commanders, (std::vector<std::string>{"monitor", "rig", "replay"}));
  // The fault box stands in the plant's place on the cabinet's domain.
  EXPECT_EQ(sensor_publishers, (std::vector<std::string>{"simulator", "faultbox", "replay"}));
  EXPECT_EQ(instructors, (std::vector<std::string>{"master", "replay"}));
}

TEST(RigIdentities, EveryTopicIsARigTopicAndEveryNodeReportsItsHealth) {
  const std::vector<std::string_view> topics = {dds::TopicTraits<hil_SensorReadings>::kName,
                                                dds::TopicTraits<hil_GroundTruth>::kName,
                                                dds::TopicTraits<hil_WinchSpeedInstructions>::kName,
                                                dds::TopicTraits<hil_WinchStates>::kName,
                                                dds::TopicTraits<hil_MissionCommand>::kName,
                                                dds::TopicTraits<hil_MissionAck>::kName,
                                                dds::TopicTraits<hil_MissionStatus>::kName,
                                                dds::TopicTraits<hil_Alarm>::kName,
                                                dds::TopicTraits<hil_FaultEvent>::kName,
                                                dds::TopicTraits<hil_NodeHealth>::kName,
                                                dds::TopicTraits<hil_CanBusLoad>::kName,
                                                dds::TopicTraits<hil_LockstepTick>::kName,
                                                dds::TopicTraits<hil_LockstepDone>::kName,
                                                dds::TopicTraits<hil_Verdict>::kName};
  for (const dds::IdentityAccess& i : dds::RigIdentities()) {
    for (std::string_view t : i.publish) EXPECT_TRUE(Has(topics, t)) << i.name << " publishes " << t;
    for (std::string_view t : i.subscribe) EXPECT_TRUE(Has(topics, t)) << i.name << " reads " << t;
    if (i.name != "rig" && i.name != "replay")
      EXPECT_TRUE(Has(i.publish, dds::TopicTraits<hil_NodeHealth>::kName)) << i.name;
  }
  EXPECT_NE(dds::FindIdentity("speed_controller"), nullptr);
  EXPECT_EQ(dds::FindIdentity("intruder"), nullptr);
}

TEST(SecuredProfile, PutsTheSecuritySectionInEveryDomainAndRefusesAProfileWithoutOneOrWithItsOwn) {
  const std::string sec = dds::SecurityElement(dds::FilesOf("/pki", "master"));
  EXPECT_NE(sec.find("<IdentityCertificate>file:/pki/master/cert.pem</IdentityCertificate>"), std::string::npos);
  EXPECT_NE(sec.find("<Permissions>file:/pki/master/permissions.p7s</Permissions>"), std::string::npos);
  EXPECT_NE(sec.find("<CRL>file:/pki/crl.pem</CRL>"), std::string::npos);
  EXPECT_NE(sec.find("init_crypto"), std::string::npos);
  const std::string two = "<CycloneDDS><Domain id=\"1\"><General/></Domain><Domain id=\"2\"></Domain></CycloneDDS>";
  const std::string out = dds::WithSecurity(two, sec);
  EXPECT_EQ(std::count(out.begin(), out.end(), '<') - std::count(two.begin(), two.end(), '<'),
            std::count(sec.begin(), sec.end(), '<') * 2);
  EXPECT_THROW(dds::WithSecurity("<CycloneDDS></CycloneDDS>", sec), std::invalid_argument);
  EXPECT_THROW(dds::WithSecurity(out, sec), std::invalid_argument);
  // Through DdsConfig: the built-in profile with the identity's section; no identity is refused.
  const std::string xml = dds::ProfileXml(dds::DdsConfig{3, "loopback", "/pki", "rig"});
  EXPECT_NE(xml.find("file:/pki/rig/key.pem"), std::string::npos);
  EXPECT_THROW(dds::ProfileXml(dds::DdsConfig{3, "loopback", "/pki", ""}), std::invalid_argument);
}

TEST(PkiDocuments, GovernanceProtectsEverythingAndPermissionsAllowExactlyTheTopics) {
  const std::string g = rig::GovernanceXml(0, 230, rig::DataProtection::kEncrypt);
  for (const char* s :
       {"<allow_unauthenticated_participants>false", "<enable_join_access_control>true",
        "<discovery_protection_kind>ENCRYPT", "<liveliness_protection_kind>ENCRYPT", "<data_protection_kind>ENCRYPT",
        "<enable_write_access_control>true", "<enable_read_access_control>true", "<max>230</max>"})
    EXPECT_NE(g.find(s), std::string::npos) << s;
  EXPECT_NE(rig::GovernanceXml(0, 9, rig::DataProtection::kSign).find("<data_protection_kind>SIGN"), std::string::npos);
  const dds::IdentityAccess& sc = *dds::FindIdentity("speed_controller");
  const Clock::time_point t0 = Clock::from_time_t(1800000000);
  const std::string p = rig::PermissionsXml(sc, "CN=x,O=y", 4, 5, t0, t0 + hours(24));
  EXPECT_NE(p.find("<subject_name>CN=x,O=y</subject_name>"), std::string::npos);
  EXPECT_NE(
      p.find("<not_before>" + XmlTime(t0) + "</not_before><not_after>" + XmlTime(t0 + hours(24)) + "</not_after>"),
      std::string::npos);
  EXPECT_NE(p.find("<default>DENY</default>"), std::string::npos);
  const std::size_t pub = p.find("<publish>"), sub = p.find("<subscribe>");
  ASSERT_NE(pub, std::string::npos);
  ASSERT_NE(sub, std::string::npos);
  EXPECT_NE(p.find("<topic>hil/winch_states</topic>", pub), std::string::npos);
  EXPECT_LT(p.find("<topic>hil/winch_states</topic>", pub), sub);
  EXPECT_GT(p.find("<topic>hil/winch_speed_instructions</topic>"), sub);
  EXPECT_EQ(p.find("hil/mission_command"), std::string::npos);
}

// A PKI made once per test process in a fresh folder (openssl, 0.5 s).
class Pki : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("hil_pki_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    rig::PkiOptions o;
    o.dir = dir_;
    o.days = 30;
    rig::PkiInit(o, WallNow());
    now_ = WallNow() + std::chrono::seconds(1);  // openssl stamps whole seconds
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  // A copy of the PKI to spoil.
  fs::path Copy(const std::string& name) {
    const fs::path d = dir_.string() + "_" + name;
    fs::remove_all(d);
    fs::copy(dir_, d, fs::copy_options::recursive);
    copies_.push_back(d);
    return d;
  }
  void TearDown() override {
    for (const fs::path& d : copies_) fs::remove_all(d);
  }
  static fs::path dir_;
  static Clock::time_point now_;
  std::vector<fs::path> copies_;
};
fs::path Pki::dir_;
Clock::time_point Pki::now_;

TEST_F(Pki, InitMakesEveryIdentityWithFilesThatPassTheChecks) {
  for (const dds::IdentityAccess& i : dds::RigIdentities()) {
    const dds::SecurityFiles f = dds::FilesOf(dir_, i.name);
    EXPECT_EQ(CheckMessage(f, now_), "") << i.name;
    EXPECT_EQ(fs::status(f.private_key).permissions() & fs::perms::others_read, fs::perms::none) << i.name;
  }
  EXPECT_EQ(fs::status(dir_ / "identity_ca.key").permissions() & fs::perms::group_read, fs::perms::none);
  EXPECT_EQ(rig::PkiDomains(dir_), (std::pair<int, int>{0, 230}));
  // A second init into the same folder is refused, unless forced.
  rig::PkiOptions again;
  again.dir = dir_;
  EXPECT_THROW(rig::PkiInit(again, now_), std::invalid_argument);
}

TEST_F(Pki, RefusesAnExpiredOrNotYetValidGrantAndCertificate) {
  const dds::SecurityFiles f = dds::FilesOf(dir_, "master");
  EXPECT_NE(CheckMessage(f, now_ + hours(24 * 31)).find("is not accepted by the identity CA"), std::string::npos);
  EXPECT_NE(CheckMessage(f, now_ - hours(24 * 2)).find("is not accepted by the identity CA"), std::string::npos);
  // A grant that expired while the certificate is still valid: re-signed with old dates.
  const fs::path d = Copy("expired");
  const dds::SecurityFiles e = dds::FilesOf(d, "master");
  std::string xml = Read(d / "master/permissions.xml");
  const auto a = xml.find("<not_after>") + 11;
  const std::string expired = XmlTime(now_ - hours(24 * 400));
  xml.replace(a, 19, expired);
  Write(d / "master/permissions.xml", xml);
  ASSERT_EQ(std::system(("openssl smime -sign -text -in " + (d / "master/permissions.xml").string() + " -out " +
                         e.permissions.string() + " -signer " + (d / "permissions_ca.pem").string() + " -inkey " +
                         (d / "permissions_ca.key").string())
                            .c_str()),
            0);
  const std::string m = CheckMessage(e, now_);
  EXPECT_NE(m.find(e.permissions.string() + ": its grant expired at " + expired), std::string::npos) << m;
}

TEST_F(Pki, RefusesATamperedDocumentAForeignSignerAWrongKeyAndAnotherSubject) {
  {
    const fs::path d = Copy("tampered");
    const dds::SecurityFiles f = dds::FilesOf(d, "monitor");
    std::string p7 = Read(f.permissions);
    const auto at = p7.find("<topic>hil/verdict</topic>");
    ASSERT_NE(at, std::string::npos);
    p7.replace(at, 26, "<topic>hil/sensor_readings</topic>");
    Write(f.permissions, p7);
    EXPECT_NE(CheckMessage(f, now_).find("its signature does not verify"), std::string::npos);
  }
  {  // signed by a CA of the intruder's own
    const fs::path d = Copy("foreign");
    const dds::SecurityFiles f = dds::FilesOf(d, "monitor");
    const std::string key = (d / "rogue.key").string(), ca = (d / "rogue.pem").string();
    ASSERT_EQ(std::system(("openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -keyout " + key +
                           " -out " + ca + " -days 2 -subj /CN=rogue 2>/dev/null")
                              .c_str()),
              0);
    ASSERT_EQ(std::system(("openssl smime -sign -text -in " + (d / "monitor/permissions.xml").string() + " -out " +
                           f.permissions.string() + " -signer " + ca + " -inkey " + key)
                              .c_str()),
              0);
    EXPECT_NE(CheckMessage(f, now_).find("its signature does not verify"), std::string::npos);
  }
  {  // another identity's key
    const fs::path d = Copy("key");
    fs::copy_file(d / "master/key.pem", d / "monitor/key.pem", fs::copy_options::overwrite_existing);
    EXPECT_NE(CheckMessage(dds::FilesOf(d, "monitor"), now_).find("is not the key of the certificate"),
              std::string::npos);
  }
  {  // the master's certificate with the monitor's permissions
    const fs::path d = Copy("subject");
    fs::copy_file(d / "monitor/permissions.p7s", d / "master/permissions.p7s", fs::copy_options::overwrite_existing);
    EXPECT_NE(CheckMessage(dds::FilesOf(d, "master"), now_).find("not for the certificate's CN=hil-master"),
              std::string::npos);
  }
  {  // a grant for a subject whose CN only begins with the certificate's
    const fs::path d = Copy("prefix");
    const Clock::time_point t = WallNow();
    Write(d / "master/permissions.xml", rig::PermissionsXml(*dds::FindIdentity("master"), "CN=hil-master-2,O=HIL rig",
                                                            0, 230, t - hours(1), t + hours(24)));
    ASSERT_EQ(std::system(("openssl smime -sign -text -in " + (d / "master/permissions.xml").string() + " -out " +
                           (d / "master/permissions.p7s").string() + " -signer " + (d / "permissions_ca.pem").string() +
                           " -inkey " + (d / "permissions_ca.key").string())
                              .c_str()),
              0);
    EXPECT_NE(CheckMessage(dds::FilesOf(d, "master"), now_).find("not for the certificate's CN=hil-master"),
              std::string::npos);
  }
  {  // a missing file
    const fs::path d = Copy("missing");
    fs::remove(d / "governance.p7s");
    EXPECT_NE(CheckMessage(dds::FilesOf(d, "master"), now_).find("governance.p7s: cannot be read"), std::string::npos);
  }
}

TEST_F(Pki, IssuesACabinetWithARolesPermissionsAndRevokesIt) {
  const fs::path d = Copy("issue");
  rig::PkiIssue(d, "cabinet-1", "master", 10, WallNow());
  const Clock::time_point later = WallNow() + std::chrono::seconds(1);
  const dds::SecurityFiles f = dds::FilesOf(d, "cabinet-1");
  EXPECT_EQ(CheckMessage(f, later), "");
  EXPECT_NE(Read(d / "cabinet-1/permissions.xml").find("<topic>hil/winch_speed_instructions</topic>"),
            std::string::npos);
  EXPECT_THROW(rig::PkiIssue(d, "cabinet-1", "master", 10, now_), std::invalid_argument);  // exists
  EXPECT_THROW(rig::PkiIssue(d, "cab/1", "master", 10, now_), std::invalid_argument);
  EXPECT_THROW(rig::PkiIssue(d, "cabinet-2", "intruder", 10, now_), std::invalid_argument);
  rig::PkiRevoke(d, "cabinet-1");
  const Clock::time_point after = WallNow() + std::chrono::seconds(1);
  const std::string m = CheckMessage(dds::FilesOf(d, "revoked-cabinet-1"), after);
  EXPECT_NE(m.find("certificate revoked"), std::string::npos) << m;
  EXPECT_EQ(CheckMessage(dds::FilesOf(d, "master"), after), "");  // the others stay valid
}

TEST(PkiOptions, RefusesBadOptionsBeforeRunningOpenssl) {
  rig::PkiOptions o;
  o.dir = fs::temp_directory_path() / ("hil_pki_bad_" + std::to_string(::getpid()));
  o.domain_max = 231;
  EXPECT_THROW(rig::PkiInit(o, WallNow()), std::invalid_argument);
  o.domain_max = 230;
  o.days = 0;
  EXPECT_THROW(rig::PkiInit(o, WallNow()), std::invalid_argument);
  o.days = 365;
  o.openssl = "/nonexistent/openssl";
  EXPECT_THROW(rig::PkiInit(o, WallNow()), std::runtime_error);
  fs::remove_all(o.dir);
  EXPECT_THROW(rig::PkiDomains("/nonexistent"), std::invalid_argument);
}

}  // namespace
