// interfaces/dds/cdr.hpp: CdrWriter makes the very bytes Cyclone DDS puts on the wire (taken
// back from a reader with dds_takecdr), ReadCdr turns them back into the sample, and bad bytes
// (short, another encapsulation, a field out of range) are refused with a reason.
//
// Domain ids: each test runs in a domain of its own, leased (tests/unit/test_domain.hpp).
#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <vector>

#include "interfaces/dds/cdr.hpp"
#include "interfaces/dds/dds.hpp"
#include "tests/interop/samples.hpp"
#include "tests/unit/alloc_counter.hpp"
#include "tests/unit/test_domain.hpp"

namespace hil::dds {
namespace {

using namespace std::chrono_literals;

std::vector<std::byte> Copy(std::span<const std::byte> s) { return {s.begin(), s.end()}; }

template <typename T>
class Cdr : public ::testing::Test {};
using AllTypes =
    ::testing::Types<hil_SensorReadings, hil_GroundTruth, hil_WinchSpeedInstructions, hil_WinchStates,
                     hil_MissionCommand, hil_MissionAck, hil_MissionStatus, hil_Alarm, hil_NodeHealth, hil_CanBusLoad>;
TYPED_TEST_SUITE(Cdr, AllTypes);

TYPED_TEST(Cdr, IsTheBytesDdsCarries) {
  using T = TypeParam;
  Participant p(DdsConfig{hil::testing::TestDomain(), "loopback"});
  Topic<T> topic(p);
  Reader<T> reader(p, topic);
  Writer<T> writer(p, topic);
  ASSERT_TRUE(writer.WaitForReaders(1, 5s));
  const T sent = interop::Make<T>();
  writer.Write(sent);
  ASSERT_TRUE(reader.WaitForData(5s));
  ddsi_serdata* sd = nullptr;
  dds_sample_info_t info{};
  ASSERT_EQ(dds_takecdr(reader.get(), &sd, 1, &info, 0), 1);
  const std::size_t size = ddsi_serdata_size(sd);
  std::vector<std::byte> wire(size);
  ddsi_serdata_to_ser(sd, 0, size, wire.data());
  ddsi_serdata_unref(sd);

  CdrWriter w;
  const std::vector<std::byte> ours = Copy(w.Write(sent));
  EXPECT_EQ(ours, wire) << TopicTraits<T>::kName << ": " << ours.size() << " bytes against the wire's " << wire.size();
  EXPECT_EQ(static_cast<unsigned>(ours[1]), 0x01u) << "CDR_LE";
}

TYPED_TEST(Cdr, ReadsBackTheSampleItWasMadeFrom) {
  using T = TypeParam;
  const T sent = interop::Make<T>();
  CdrWriter w;
  T got{};
  std::string why;
  ASSERT_TRUE(ReadCdr(w.Write(sent), got, &why)) << why;
  EXPECT_EQ(0, std::memcmp(&sent, &got, sizeof(T))) << TopicTraits<T>::kName;
}

TEST(Cdr, WritingASteadyStreamDoesNotAllocate) {
  CdrWriter w;
  hil_WinchStates s = interop::Make<hil_WinchStates>();
  (void)w.Write(s);  // the buffers grow once
  hil::test::AllocationCounter c;
  std::size_t bytes = 0;
  for (int i = 0; i < 1000; ++i) {
    s.seq = static_cast<std::uint64_t>(i);
    bytes += w.Write(s).size();
  }
  EXPECT_EQ(c.Stop(), 0u);
  EXPECT_GT(bytes, 0u);
}

TEST(Cdr, BadBytesAreRefusedWithAReason) {
  CdrWriter w;
  const hil_MissionStatus good = interop::Make<hil_MissionStatus>();
  const std::vector<std::byte> bytes = Copy(w.Write(good));
  hil_MissionStatus out{};
  std::string why;

  EXPECT_FALSE(ReadCdr(std::span<const std::byte>(bytes.data(), 3), out, &why));
  EXPECT_NE(why.find("encapsulation header"), std::string::npos) << why;

  std::vector<std::byte> xcdr2 = bytes;
  xcdr2[1] = std::byte{0x07};  // D_CDR2_LE: not the plain XCDR1 the rig's types travel as
  EXPECT_FALSE(ReadCdr(xcdr2, out, &why));
  EXPECT_NE(why.find("not plain CDR"), std::string::npos) << why;

  EXPECT_FALSE(ReadCdr(std::span<const std::byte>(bytes.data(), bytes.size() - 8), out, &why));
  EXPECT_NE(why.find("not a valid sample"), std::string::npos) << why;

  // MissionStatus.state: an enumerator past the last one.
  hil_MissionStatus bad = good;
  const std::int32_t past = hil_MISSION_EMERGENCY_STOP + 1;
  std::memcpy(&bad.state, &past, sizeof past);
  EXPECT_FALSE(ReadCdr(w.Write(bad), out, &why)) << "state " << past << " was taken";
}

}  // namespace
}  // namespace hil::dds
