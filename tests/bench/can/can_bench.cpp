// Cost of the CAN codec and the virtual bus. Target: encode+decode of a full cycle
// (SYNC + 8 TPDO1 + 8 RPDO1) < 2 us.
#include <benchmark/benchmark.h>

#include <array>
#include <chrono>

#include "interfaces/can/bus.hpp"
#include "interfaces/can/canopen.hpp"

namespace {

using namespace hil::can;

void BM_EncodeDecodeFullCycle(benchmark::State& state) {
  std::array<CanFrame, 17> frames;
  Decoder dec;
  double v = 0.01;
  std::uint8_t counter = 1;
  for (auto _ : state) {
    int k = 0;
    Encode(Sync{true, counter}, frames[k++]);
    counter = static_cast<std::uint8_t>(counter == 240 ? 1 : counter + 1);
    for (std::uint8_t n = 1; n <= kNumDrives; ++n) Encode(Tpdo1{n, 12.3 + n, 4.5e6 - n, 3}, frames[k++]);
    for (std::uint8_t n = 1; n <= kNumDrives; ++n) Encode(Rpdo1{n, v * n, 1}, frames[k++]);
    double sum = 0;
    for (const CanFrame& f : frames) {
      Message m;
      if (dec.Decode(f, m).ok() && m.kind == MessageKind::kTpdo1) sum += m.tpdo1.speed_rad_s;
    }
    benchmark::DoNotOptimize(sum);
    benchmark::ClobberMemory();
    v = -v;
  }
  state.SetItemsProcessed(state.iterations() * 17);
}
BENCHMARK(BM_EncodeDecodeFullCycle);

void BM_VirtualBusSendReceive(benchmark::State& state) {
  auto a = OpenBus("virtual://bench").bus;
  auto b = OpenBus("virtual://bench").bus;
  CanFrame f, g;
  Encode(Tpdo1{1, 1.0, 2.0, 3}, f);
  for (auto _ : state) {
    a->Send(f);
    b->Receive(g, std::chrono::nanoseconds(0));
    benchmark::DoNotOptimize(g);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_VirtualBusSendReceive);

void BM_MasterAndDrivesOneCycle(benchmark::State& state) {
  Master master{Master::Config{}};
  std::array<DriveNode, kNumDrives> drives{DriveNode{{1}}, DriveNode{{2}}, DriveNode{{3}}, DriveNode{{4}},
                                           DriveNode{{5}}, DriveNode{{6}}, DriveNode{{7}}, DriveNode{{8}}};
  std::int64_t now = 0;
  FrameOut boot;
  for (auto& d : drives) d.PowerOn(now, boot);
  master.Start(now, boot);
  for (const CanFrame& f : boot)
    for (auto& d : drives) d.OnFrame(f, now, boot);
  const std::array<double, kNumDrives> u{0.01, 0.02, 0.03, 0.04, -0.01, -0.02, -0.03, -0.04};
  for (auto _ : state) {
    now += kSyncPeriodNs;
    FrameOut out, replies;
    master.Tick(now, out);
    master.SendValveCommands(u, out);
    for (const CanFrame& f : out)
      for (auto& d : drives) d.OnFrame(f, now, replies);
    FrameOut none;
    for (const CanFrame& f : replies) master.OnFrame(f, now, none);
    benchmark::DoNotOptimize(master.counters().tpdos);
  }
}
BENCHMARK(BM_MasterAndDrivesOneCycle);

}  // namespace

BENCHMARK_MAIN();
