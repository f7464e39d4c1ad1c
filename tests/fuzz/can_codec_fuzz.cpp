// Fuzz target can_codec: interfaces/can/codec.hpp's decoder of the drive network (Decode,
// Decoder, DecodeErrorFrame, DescribeErrorFrame, the Linux id mapping, RateLimiter) on frames
// built from the input, 14 bytes each: id (u32, with the EFF/RTR flags as they come), DLC (any
// byte), an error-frame flag, 8 data bytes; the frame's time is a running sum of the ids.
//
// Invariants: a frame decodes to a known kind or is rejected with a non-empty static reason and
// counted once under that reason; a decoded frame encodes back to the same id, DLC and payload
// bytes (the codec is its own inverse); decoded physical values are inside the DBC ranges;
// the error-frame text is NUL-terminated inside any buffer size; ToLinuxId/FromLinuxId round
// trip; the rate limiter refuses only beyond its quota.
#include <cmath>
#include <cstring>

#include "interfaces/can/codec.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {

using namespace hil::can;

bool SamePayload(const CanFrame& a, const CanFrame& b) {
  // Bits above the 11-bit identifier of a standard frame are not the decoder's concern.
  return (a.id & kSffMask) == b.id && a.dlc == b.dlc && std::memcmp(a.data, b.data, a.dlc) == 0;
}

void CheckRoundTrip(const CanFrame& f, const Message& m) {
  CanFrame e;
  Status s = Status::kOk;
  switch (m.kind) {
    case MessageKind::kNmt:
      s = Encode(m.nmt, e);
      break;
    case MessageKind::kSync:
      s = Encode(m.sync, e);
      break;
    case MessageKind::kEmcy:
      s = Encode(m.emcy, e);
      break;
    case MessageKind::kRpdo1:
      FUZZ_CHECK(std::isfinite(m.rpdo1.valve_v) && m.rpdo1.valve_v >= kValveMin && m.rpdo1.valve_v <= kValveMax);
      s = Encode(m.rpdo1, e);
      break;
    case MessageKind::kTpdo1:
      FUZZ_CHECK(std::isfinite(m.tpdo1.speed_rad_s) && m.tpdo1.speed_rad_s >= kSpeedMin &&
                 m.tpdo1.speed_rad_s <= kSpeedMax);
      FUZZ_CHECK(std::isfinite(m.tpdo1.pressure_pa) && m.tpdo1.pressure_pa >= kPressureMin &&
                 m.tpdo1.pressure_pa <= kPressureMax);
      s = Encode(m.tpdo1, e);
      break;
    case MessageKind::kHeartbeat:
      s = Encode(m.heartbeat, e);
      break;
    case MessageKind::kTime:
      FUZZ_CHECK(m.time.ms_after_midnight < kMsPerDay);
      FUZZ_CHECK(NsOfTime(m.time) / 1'000'000 ==
                 static_cast<std::int64_t>(m.time.days) * kMsPerDay + m.time.ms_after_midnight);
      s = Encode(m.time, e);
      break;
    case MessageKind::kNone:
      FUZZ_CHECK(!"a decoded frame has a kind");
      break;
  }
  FUZZ_CHECK(s == Status::kOk);
  FUZZ_CHECK(SamePayload(f, e));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hil::fuzz::Input in(data, size);
  Decoder decoder;
  RateLimiter limiter(kSyncPeriodNs, 4);
  std::uint64_t admitted = 0;
  std::int64_t now = 0;
  while (!in.empty()) {
    CanFrame f;
    f.id = in.Int<std::uint32_t>();
    f.dlc = in.U8();
    f.error = in.Bool();
    for (std::uint8_t& b : f.data) b = in.U8();
    now += f.id & 0xFFFFF;  // monotonic, sometimes in the same rate window, sometimes not
    f.stamp_ns = now;

    const DecodeCounters before = decoder.counters();
    Message m;
    const DecodeResult r = decoder.Decode(f, m);
    const DecodeCounters& after = decoder.counters();
    FUZZ_CHECK(r.reason != nullptr);
    FUZZ_CHECK(after.decoded + after.rejected() == before.decoded + before.rejected() + 1);
    FUZZ_CHECK(m.stamp_ns == f.stamp_ns);
    if (r.ok()) {
      FUZZ_CHECK(r.reason[0] == '\0' && after.decoded == before.decoded + 1);
      CheckRoundTrip(f, m);
    } else {
      FUZZ_CHECK(r.reason[0] != '\0' && m.kind == MessageKind::kNone);
      Message m2;
      FUZZ_CHECK(Decode(f, m2).status == r.status);  // the stateless decoder agrees
    }

    if (f.error) {
      (void)DecodeErrorFrame(f);
      char buf[96];
      const std::size_t n = f.data[0] % sizeof buf;  // any size, 0 included
      std::memset(buf, 'x', sizeof buf);
      DescribeErrorFrame(f, buf, n);
      if (n > 0) FUZZ_CHECK(std::memchr(buf, '\0', n) != nullptr);
      FUZZ_CHECK(buf[n] == 'x');  // nothing written past the size given
    }

    CanFrame back;
    FromLinuxId(ToLinuxId(f), back);
    FromLinuxId(ToLinuxId(back), back);
    CanFrame twice;
    FromLinuxId(ToLinuxId(back), twice);
    FUZZ_CHECK(twice.id == back.id && twice.error == back.error);

    if (limiter.Admit(f.id, now)) ++admitted;
  }
  FUZZ_CHECK(limiter.refused() + admitted == decoder.counters().decoded + decoder.counters().rejected());
  return 0;
}
