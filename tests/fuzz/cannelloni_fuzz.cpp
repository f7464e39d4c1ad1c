// Fuzz target cannelloni: interfaces/can/bus.hpp's UnpackCannelloni, the parser of every UDP
// datagram a udp:// bus receives, on the input as one datagram.
//
// Invariants: it returns -1 with a non-empty reason, or the frame count of the header with an
// empty reason, having delivered exactly that many frames; every frame has DLC <= 8; the frames
// of a valid datagram packed again with PackCannelloni parse back to the same frames (so what
// the rig forwards is what it read).
#include <cstring>
#include <vector>

#include "interfaces/can/bus.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {

using namespace hil::can;

bool Same(const CanFrame& a, const CanFrame& b) {
  return a.id == b.id && a.error == b.error && a.dlc == b.dlc && std::memcmp(a.data, b.data, sizeof a.data) == 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<CanFrame> frames;
  const char* reason = nullptr;
  const int n = UnpackCannelloni(
      data, size, [&](const CanFrame& f) { frames.push_back(f); }, &reason);
  FUZZ_CHECK(reason != nullptr);
  for (const CanFrame& f : frames) FUZZ_CHECK(f.dlc <= 8);
  if (n < 0) {
    FUZZ_CHECK(n == -1 && reason[0] != '\0');
    return 0;
  }
  FUZZ_CHECK(reason[0] == '\0');
  FUZZ_CHECK(static_cast<std::size_t>(n) == frames.size());
  FUZZ_CHECK(size >= kCannelloniHeaderSize && n == ((data[3] << 8) | data[4]));

  // A remote frame carries no data bytes on the wire: what it had in `data` is not its content.
  for (CanFrame& f : frames)
    if ((f.id & kRtrFlag) && !f.error) std::memset(f.data, 0, sizeof f.data);
  std::vector<std::uint8_t> packed(kCannelloniHeaderSize + frames.size() * 13 + 1);
  const std::size_t len = PackCannelloni(frames, data[2], packed.data(), packed.size());
  FUZZ_CHECK(len > 0 || frames.empty());
  if (len == 0) return 0;
  std::vector<CanFrame> again;
  const int m = UnpackCannelloni(
      packed.data(), len, [&](const CanFrame& f) { again.push_back(f); }, &reason);
  FUZZ_CHECK(m == n && again.size() == frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    CanFrame a = again[i];
    if ((a.id & kRtrFlag) && !a.error) std::memset(a.data, 0, sizeof a.data);
    FUZZ_CHECK(Same(a, frames[i]));
  }
  return 0;
}
