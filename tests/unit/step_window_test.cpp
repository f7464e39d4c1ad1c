// Unit tests of interfaces/node/step_window (a lockstep node's samples by step) and of the
// input accounting of interfaces/node/health (InputLedger).
#include "interfaces/node/step_window.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "interfaces/node/health.hpp"

namespace hil::node {
namespace {

struct Sample {
  std::int64_t sample_time_ns = 0;
  int value = 0;
};
constexpr std::int64_t kStep = 5'000'000;
Sample At(std::int64_t step, int value) { return Sample{step * kStep, value}; }

TEST(StepWindow, TheSampleOfAStepIsTheOneOfItsTimeWhateverCameAfter) {
  StepWindow<Sample, 4> w(kStep, 1);
  EXPECT_EQ(w.Put(At(0, 10)), StepAdmission::kAccepted);
  EXPECT_EQ(w.Put(At(1, 11)), StepAdmission::kAccepted);
  ASSERT_NE(w.At(0), nullptr);
  EXPECT_EQ(w.At(0)->value, 10);
  EXPECT_EQ(w.At(1)->value, 11);
  EXPECT_EQ(w.At(2), nullptr) << "not in yet";
  // A second sample of a step (from outside the rig, a late copy) does not replace the first.
  EXPECT_EQ(w.Put(At(0, 99)), StepAdmission::kDuplicate);
  EXPECT_EQ(w.At(0)->value, 10);
  EXPECT_EQ(w.refused(StepAdmission::kDuplicate), 1u);
}

TEST(StepWindow, SamplesOutsideTheWindowOrOffTheGridAreRefusedAndCounted) {
  StepWindow<Sample, 4> w(kStep, 20);  // a sample every 20 steps (100 ms)
  EXPECT_EQ(w.Put(At(20, 1)), StepAdmission::kAccepted);
  EXPECT_EQ(w.Put(At(7, 1)), StepAdmission::kOffGrid);
  EXPECT_EQ(w.Put(Sample{3, 1}), StepAdmission::kOffGrid) << "not a multiple of the step";
  EXPECT_EQ(w.Put(Sample{-kStep * 20, 1}), StepAdmission::kOffGrid);
  EXPECT_EQ(w.Put(At(80, 1)), StepAdmission::kOutOfWindow) << "four slots of 20 steps: 0..79";
  EXPECT_EQ(w.Put(Sample{4'000'000'000'000'000'000LL, 1}), StepAdmission::kOutOfWindow) << "far in the future (4e9 s)";
  EXPECT_EQ(w.refused(), 5u);
  // The window moves on: older steps are refused, newer ones fit.
  w.Release(21);
  EXPECT_EQ(w.At(20), nullptr) << "released";
  EXPECT_EQ(w.Put(At(20, 2)), StepAdmission::kOutOfWindow);
  EXPECT_EQ(w.Put(At(80, 3)), StepAdmission::kAccepted);
  EXPECT_EQ(w.At(80)->value, 3);
}

// A flood of samples of other steps cannot push out the one a step needs.
TEST(StepWindow, AFloodOfOtherStepsLeavesTheNeededSampleInPlace) {
  StepWindow<Sample, 4> w(kStep, 1);
  ASSERT_EQ(w.Put(At(3, 7)), StepAdmission::kAccepted);
  for (int i = 0; i < 100000; ++i) w.Put(At(1000 + i, 0));
  ASSERT_NE(w.At(3), nullptr);
  EXPECT_EQ(w.At(3)->value, 7);
  EXPECT_EQ(w.refused(StepAdmission::kOutOfWindow), 100000u);
}

TEST(InputLedger, CountsPerNamedPortAndFillsTheHealth) {
  InputLedger l;
  const std::size_t can = l.AddPort("can udp://20001@127.0.0.1:20000");
  const std::size_t dds = l.AddPort(std::string(100, 'x'));  // a longer name is cut
  l[can].foreign = 3;
  l[can].lost = 2;
  l[dds].extra = 5;
  EXPECT_EQ(l.total(), 10u);
  hil_NodeHealth h{};
  l.Fill(h);
  ASSERT_EQ(h.input_port_count, 2u);
  EXPECT_STREQ(h.input_ports[0].port, "can udp://20001@127.0.0.1:20000");
  EXPECT_EQ(h.input_ports[0].foreign, 3u);
  EXPECT_EQ(h.input_ports[0].lost, 2u);
  EXPECT_EQ(std::strlen(h.input_ports[1].port), sizeof h.input_ports[1].port - 1);
  EXPECT_EQ(h.input_ports[1].extra, 5u);
  for (std::size_t i = 2; i < InputLedger::kMaxPorts; ++i) l.AddPort("p");
  EXPECT_THROW(l.AddPort("one too many"), std::length_error);
}

}  // namespace
}  // namespace hil::node
