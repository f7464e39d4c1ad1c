// Fuzz target candump: interfaces/can/candump_log.hpp's ParseCandumpLine, which reads every line
// of a candump -l log given to `hil-rig replay --can-log`, on the input split into lines at
// '\n' (as the replay reads the file), each also parsed with its interface name taken.
//
// Invariants: a parsed frame has DLC <= 8, a time >= 0 and no RTR flag on an error frame; the
// same line parses the same with and without the interface; a parsed frame written back with
// FormatCandumpLine (its interface name without NUL) parses to the same frame (same id, flags, payload, time to the
// microsecond the format keeps), so a log the rig reads is a log it could have written.
#include <cstring>
#include <string>
#include <string_view>

#include "interfaces/can/candump_log.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {

using namespace hil::can;

void CheckLine(std::string_view line) {
  CanFrame f;
  std::string iface;
  const bool ok = ParseCandumpLine(line, f, &iface);
  CanFrame g;
  FUZZ_CHECK(ParseCandumpLine(line, g) == ok);
  if (!ok) return;
  FUZZ_CHECK(f.id == g.id && f.dlc == g.dlc && f.stamp_ns == g.stamp_ns);
  FUZZ_CHECK(f.dlc <= 8);
  FUZZ_CHECK(f.stamp_ns >= 0);
  FUZZ_CHECK(!(f.error && (f.id & kRtrFlag)));

  // The writer takes an interface name (printed with %.*s, which stops at a NUL): a read name
  // with a NUL in it cannot be written back whole.
  if (iface.find('\0') != std::string::npos) return;
  std::string buf(96 + iface.size(), '\0');
  const std::size_t n = FormatCandumpLine(f, iface, buf.data(), buf.size());
  FUZZ_CHECK(n > 0 && n < buf.size());
  CanFrame h;
  std::string iface2;
  FUZZ_CHECK(ParseCandumpLine(std::string_view(buf.data(), n), h, &iface2));
  FUZZ_CHECK(iface2 == iface);
  FUZZ_CHECK(h.id == f.id && h.error == f.error);
  FUZZ_CHECK(h.stamp_ns / 1000 == f.stamp_ns / 1000);
  if (!(f.id & kRtrFlag)) {  // the format writes a remote frame's DLC as nothing
    FUZZ_CHECK(h.dlc == f.dlc);
    FUZZ_CHECK(std::memcmp(h.data, f.data, f.dlc) == 0);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  while (!text.empty()) {
    const std::size_t nl = text.find('\n');
    CheckLine(text.substr(0, nl == std::string_view::npos ? text.size() : nl + 1));
    if (nl == std::string_view::npos) break;
    text.remove_prefix(nl + 1);
  }
  return 0;
}
