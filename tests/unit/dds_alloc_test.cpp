// No C++ heap allocation per write, take or loaned take in steady state. This file replaces
// the global allocation functions with counting ones (as closed_loop_test.cpp does). Cyclone
// itself allocates with malloc, which these counters do not see: they check the C++ layer.
// Each measurement on a DDS domain of its own, leased (interfaces/dds/domain_lease.hpp).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <new>

#include "interfaces/dds/dds.hpp"
#include "interfaces/dds/domain_lease.hpp"
#include "interfaces/time/clock.hpp"
#include "tests/interop/samples.hpp"
#include "tests/unit/alloc_counter.hpp"

namespace {

// The tests' clock for publish stamps (the layer reads none of its own).
hil::time::MonotonicClock g_clock;

}  // namespace

namespace hil::dds {
namespace {

using namespace std::chrono_literals;

template <typename T>
std::uint64_t AllocationsPerCycle(bool loaned) {
  const DomainLease domain = DomainLease::Acquire();  // one per call: each its own domain
  Participant p(DdsConfig{domain.first(), "loopback"});
  Topic<T> topic(p);
  Reader<T> reader(p, topic);
  Writer<T> writer(p, topic);
  WaitSet ws(p);
  ws.Attach(reader, 1);
  EXPECT_TRUE(writer.WaitForReaders(1, 5s));
  T s = interop::Make<T>();
  std::array<T, 4> out{};
  auto cycle = [&] {
    writer.Publish(s, g_clock.Now());
    ws.Wait(1s);
    if (loaned) {
      auto loan = reader.TakeLoaned(4);
      (void)loan;
    } else {
      (void)reader.Take(out);
    }
  };
  for (int i = 0; i < 100; ++i) cycle();  // warm up
  hil::test::AllocationCounter counter;
  for (int i = 0; i < 1000; ++i) cycle();
  const std::uint64_t allocations = counter.Stop();
  EXPECT_GE(reader.accepted(), 1000u);
  return allocations;
}

TEST(DdsAllocation, WriteAndTakeDoNotAllocate) {
  EXPECT_EQ(AllocationsPerCycle<hil_SensorReadings>(false), 0u);
  EXPECT_EQ(AllocationsPerCycle<hil_WinchSpeedInstructions>(false), 0u);
  EXPECT_EQ(AllocationsPerCycle<hil_NodeHealth>(false), 0u);
}

TEST(DdsAllocation, LoanedTakeDoesNotAllocate) {
  EXPECT_EQ(AllocationsPerCycle<hil_WinchStates>(true), 0u);
  EXPECT_EQ(AllocationsPerCycle<hil_MissionCommand>(true), 0u);
}

}  // namespace
}  // namespace hil::dds
