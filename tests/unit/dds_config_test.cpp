// DdsConfig parsing and the errors of a bad profile or domain id. Participants' domains are
// leased (tests/unit/test_domain.hpp).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "interfaces/dds/dds.hpp"
#include "interfaces/dds/domain_lease.hpp"
#include "tests/unit/test_domain.hpp"

namespace hil::dds {
namespace {

std::string ErrorOf(auto f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DdsConfigTest, ParsesGoodValues) {
  DdsConfig c = ParseDdsConfig("0", "loopback");
  EXPECT_EQ(c.domain_id, 0);
  EXPECT_EQ(c.profile, "loopback");
  c = ParseDdsConfig("232", "multihost");
  EXPECT_EQ(c.domain_id, 232);
  c = ParseDdsConfig("7", "/etc/hil/cyclone.xml");
  EXPECT_EQ(c.profile, "/etc/hil/cyclone.xml");
}

TEST(DdsConfigTest, BadDomainIdNamesKeyValueAndExpected) {
  for (const char* bad : {"233", "-1", "", "12a", "1e3", " 5"}) {
    const std::string m = ErrorOf([&] { ParseDdsConfig(bad, "loopback"); });
    EXPECT_EQ(m, std::string("dds.domain_id: '") + bad + "' is not valid: expected an integer 0..232");
  }
}

TEST(DdsConfigTest, BadProfileNamesKeyValueAndExpected) {
  const std::string m = ErrorOf([] { ParseDdsConfig("3", "loopbak"); });
  EXPECT_EQ(m,
            "dds.profile: 'loopbak' is not valid: expected \"loopback\", \"multihost\" or the "
            "path of a Cyclone XML file");
  EXPECT_NE(ErrorOf([] { ParseDdsConfig("3", ""); }).find("dds.profile: ''"), std::string::npos);
}

TEST(DdsConfigTest, ParticipantRejectsABadDomainId) {
  DdsConfig c{233, "loopback"};
  const std::string m = ErrorOf([&] { Participant p(c); });
  EXPECT_EQ(m, "dds.domain_id: '233' is not valid: expected an integer 0..232");
}

TEST(DdsConfigTest, ParticipantRejectsAMissingProfileFile) {
  DdsConfig c{84, "/nonexistent/cyclone.xml"};
  const std::string m = ErrorOf([&] { Participant p(c); });
  EXPECT_NE(m.find("dds.profile: '/nonexistent/cyclone.xml' is not valid: expected a readable"), std::string::npos)
      << m;
}

TEST(DdsConfigTest, ParticipantRejectsAnInvalidXml) {
  const std::string path = ::testing::TempDir() + "hil_dds_bad_profile.xml";
  {
    std::ofstream f(path);
    f << "<CycloneDDS><Domain id=\"any\"><General><NoSuchElement/></General></Domain></CycloneDDS>";
  }
  DdsConfig c{85, path};
  const std::string m = ErrorOf([&] { Participant p(c); });
  EXPECT_NE(m.find("dds_create_domain failed: "), std::string::npos) << m;
  EXPECT_NE(m.find(path), std::string::npos) << m;
  std::remove(path.c_str());
}

TEST(DdsConfigTest, ParticipantAcceptsAProfileFile) {
  const std::string path = ::testing::TempDir() + "hil_dds_good_profile.xml";
  {
    std::ofstream f(path);
    f << BuiltinProfileXml("loopback");
  }
  const int domain = hil::testing::TestDomain();
  Participant p(DdsConfig{domain, path});
  EXPECT_GT(p.get(), 0);
  EXPECT_EQ(p.domain_id(), domain);
  std::remove(path.c_str());
}

TEST(DdsConfigTest, BuiltinProfilesAreLoopbackAndMultihost) {
  const auto lo = BuiltinProfileXml("loopback");
  EXPECT_NE(lo.find("<NetworkInterface name=\"lo\"/>"), std::string_view::npos);
  EXPECT_NE(lo.find("<AllowMulticast>false</AllowMulticast>"), std::string_view::npos);
  EXPECT_NE(lo.find("<Peer address=\"127.0.0.1\"/>"), std::string_view::npos);
  EXPECT_NE(lo.find("<MaxAutoParticipantIndex>"), std::string_view::npos);
  EXPECT_FALSE(BuiltinProfileXml("multihost").empty());
  EXPECT_TRUE(BuiltinProfileXml("other").empty());
  // Both create a domain.
  const DomainLease two = DomainLease::Acquire({.count = 2, .lowest = 1, .highest = 232, .dir = {}});
  { Participant p(DdsConfig{two.first(), "loopback"}); }
  { Participant p(DdsConfig{two.first() + 1, "multihost"}); }
}

}  // namespace
}  // namespace hil::dds
