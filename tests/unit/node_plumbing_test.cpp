// Unit tests of what every node shell shares: the alarm publisher (one sample per alarm on
// hil/alarm, with the node's name, the contract's code and the text cut to the IDL's bound) and
// the health cadence (real time: every period; lockstep: every period of simulated time and at
// least every period of wall time).
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "interfaces/dds/dds.hpp"
#include "interfaces/node/alarm.hpp"
#include "interfaces/node/health.hpp"
#include "interfaces/time/clock.hpp"
#include "tests/unit/test_domain.hpp"

namespace hil::node {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;

TEST(HealthCadence, RealTimeIsDueAtOnceAndThenEveryPeriod) {
  HealthCadence c(seconds(1));
  EXPECT_TRUE(c.Due(milliseconds(0)));
  EXPECT_FALSE(c.Due(milliseconds(999)));
  EXPECT_TRUE(c.Due(milliseconds(1000)));
  EXPECT_FALSE(c.Due(milliseconds(1500)));
  EXPECT_TRUE(c.Due(milliseconds(2600))) << "late: due, and the next period counts from here";
  EXPECT_FALSE(c.Due(milliseconds(3500)));
  EXPECT_TRUE(c.Due(milliseconds(3600)));
}

TEST(HealthCadence, LockstepIsDueEveryPeriodOfSimulatedTimeAndOfWallTime) {
  HealthCadence c(seconds(1));
  const auto step = milliseconds(5);  // 200 steps a period
  c.Start(seconds(100));
  int due = 0;
  // 1000 steps of simulated time in 0.5 s of wall time: due at steps 0, 200, ..., 800.
  for (std::int64_t k = 0; k < 1000; ++k) due += c.DueAtStep(k, step, seconds(100) + milliseconds(k / 2));
  EXPECT_EQ(due, 5);
  // A slow run: steps 1001..1010 take 0.3 s of wall time each. The last true was at step 800
  // (wall 100.4 s): due again once 1 s of wall time has passed since, and so on.
  std::vector<std::int64_t> at;
  for (std::int64_t k = 1001; k <= 1010; ++k)
    if (c.DueAtStep(k, step, seconds(101) + (k - 1000) * milliseconds(300))) at.push_back(k);
  EXPECT_EQ(at, (std::vector<std::int64_t>{1002, 1006, 1010}));
}

// The test's own loopback domain (leased: tests/unit/test_domain.hpp).
dds::DdsConfig Loopback() {
  dds::DdsConfig c;
  c.domain_id = hil::testing::TestDomain();
  c.profile = "loopback";
  return c;
}

TEST(AlarmPublisher, EachAlarmIsOneSampleWithTheNodesNameCodeAndText) {
  const dds::Participant part(Loopback());
  const time::SimulatedClock clock(std::chrono::nanoseconds(42));
  const dds::Topic<hil_Alarm> topic(part);
  dds::Reader<hil_Alarm> reader(part, topic);
  AlarmPublisher alarms(part, "hil-test-node-with-a-name-longer-than-the-sixty-four-bytes-of-the-idl", clock);
  ASSERT_TRUE(alarms.Raise(hil_SEVERITY_CRITICAL, hil_ALARM_DRIVE1_LOST + 2, milliseconds(1500),
                           "drive %d lost (no heartbeat for %d ms)", 3, 250));
  const std::string long_text(300, 'x');
  ASSERT_TRUE(
      alarms.Raise(hil_SEVERITY_INFO, hil_ALARM_INSTRUCTIONS_BACK, milliseconds(1505), "%s", long_text.c_str()));
  EXPECT_EQ(alarms.raised(), 2u);
  EXPECT_EQ(alarms.dropped(), 0u);

  std::vector<hil_Alarm> got;
  hil_Alarm a;
  for (int i = 0; i < 500 && got.size() < 2; ++i) {
    while (reader.TakeOne(a)) got.push_back(a);
    if (got.size() < 2) reader.WaitForData(milliseconds(10));
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].code, 32u);
  EXPECT_EQ(got[0].severity, hil_SEVERITY_CRITICAL);
  EXPECT_EQ(got[0].sample_time_ns, 1'500'000'000);
  EXPECT_EQ(got[0].publish_time_ns, 42) << "stamped by the clock it was given";
  EXPECT_STREQ(got[0].text, "drive 3 lost (no heartbeat for 250 ms)");
  EXPECT_EQ(std::string(got[0].source).size(), sizeof(got[0].source) - 1) << "cut to the IDL's bound";
  EXPECT_EQ(std::string(got[1].text), long_text.substr(0, sizeof(got[1].text) - 1));
  EXPECT_EQ(got[1].code, hil_ALARM_INSTRUCTIONS_BACK);
}

}  // namespace
}  // namespace hil::node
