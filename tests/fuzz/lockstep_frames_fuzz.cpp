// Fuzz target lockstep_frames: interfaces/can/lockstep_frames.hpp, which decides which CAN
// frames belong to which lockstep step (SyncGroups on the simulator's side, StepFrames on the
// speed controller's), on frames built from the input: 13 bytes each (id u32 with its flags as
// they come, DLC, error flag, 8 data bytes, then one byte that sends the frame to either side
// or moves StepFrames to another awaited step). Every few frames a well-formed step of the
// controller (RPDO1s and the next SYNC) or of the drives (TPDO1s and TIME) goes in between, as
// on a bus where the rig's traffic and outside traffic meet.
//
// Invariants: a closed step ends with the SYNC of exactly the next step and holds only frames
// the drives take, at most kMaxStepFrames; the synced step moves by one at a close and never
// otherwise; a complete StepFrames holds only frames the master takes and no TIME; counters
// never go back; a legit step whose SYNC is the next one always closes.
#include "interfaces/can/lockstep_frames.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {

using namespace hil::can;

CanFrame Frame(std::uint32_t id, std::uint8_t dlc, std::uint8_t first) {
  CanFrame f;
  f.id = id;
  f.dlc = dlc;
  f.data[0] = first;
  return f;
}

void CheckClosed(const SyncGroups& g) {
  const auto closed = g.TakeClosed();
  FUZZ_CHECK(!closed.empty() && closed.size() <= kMaxStepFrames);
  FUZZ_CHECK(closed.back().id == kCobSync && closed.back().dlc >= 1);
  FUZZ_CHECK(closed.back().data[0] == SyncCounterOfStep(g.synced_step()));
  for (const CanFrame& f : closed) FUZZ_CHECK(TakenByDrives(f));
}

bool Monotone(const StepFrameCounts& before, const StepFrameCounts& after) {
  return after.foreign >= before.foreign && after.malformed >= before.malformed && after.extra >= before.extra;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hil::fuzz::Input in(data, size);
  SyncGroups groups;
  StepFrames steps;
  std::int64_t awaited = 0;
  steps.Await(awaited);
  for (int n = 0; !in.empty(); ++n) {
    CanFrame f;
    f.id = in.Int<std::uint32_t>();
    f.dlc = in.U8();
    f.error = in.Bool();
    for (std::uint8_t& b : f.data) b = in.U8();
    const std::uint8_t where = in.U8();

    if ((where & 3u) == 3u) {  // StepFrames awaits another step (a multiple of 5 ms, or not)
      awaited = static_cast<std::int64_t>(f.id) * ((where & 4u) ? 5'000'000 : 1'000'000);
      steps.Await(awaited);
    } else if (where & 1u) {
      const std::int64_t before_step = groups.synced_step();
      const StepFrameCounts before = groups.counts();
      const SyncGroups::Result r = groups.Add(f);
      FUZZ_CHECK(Monotone(before, groups.counts()));
      if (r == SyncGroups::Result::kStepClosed) {
        FUZZ_CHECK(groups.synced_step() == before_step + 1);
        CheckClosed(groups);
      } else {
        FUZZ_CHECK(groups.synced_step() == before_step);
      }
      if (r == SyncGroups::Result::kPending) FUZZ_CHECK(TakenByDrives(f) && f.id != kCobSync);
    } else {
      const StepFrameCounts before = steps.counts();
      const StepFrames::Result r = steps.Add(f);
      FUZZ_CHECK(Monotone(before, steps.counts()));
      if (r == StepFrames::Result::kComplete) {
        FUZZ_CHECK(f.id == kCobTime);
        FUZZ_CHECK(steps.frames().size() <= kMaxStepFrames);
        for (const CanFrame& g : steps.frames()) FUZZ_CHECK(TakenByMaster(g) && g.id != kCobTime);
        steps.Await(awaited);
      }
    }
    // The rig's own traffic in between: a step of the controller whose SYNC is the next one
    // always closes (whatever came before it), and a step of the drives with its own TIME
    // always completes.
    if (n % 7 == 6) {
      const std::int64_t next = groups.synced_step() + 1;
      for (std::uint8_t d = 1; d <= kNumDrives; ++d) groups.Add(Frame(kCobRpdo1 + d, 6, d));
      FUZZ_CHECK(groups.Add(Frame(kCobSync, 1, SyncCounterOfStep(next))) == SyncGroups::Result::kStepClosed);
      CheckClosed(groups);
      const std::int64_t t = (next + 1) * 5'000'000;
      steps.Await(t);
      for (std::uint8_t d = 1; d <= kNumDrives; ++d) steps.Add(Frame(kCobTpdo1 + d, 8, d));
      CanFrame time;
      FUZZ_CHECK(Encode(TimeOfNs(t), time) == Status::kOk);
      FUZZ_CHECK(steps.Add(time) == StepFrames::Result::kComplete);
      FUZZ_CHECK(steps.frames().size() >= kNumDrives || steps.frames().size() == kMaxStepFrames);
      steps.Await(awaited);
    }
  }
  return 0;
}
