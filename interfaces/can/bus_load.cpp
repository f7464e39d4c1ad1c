#include "interfaces/can/bus_load.hpp"

#include <cmath>

namespace hil::can {
namespace {
constexpr double kNsPerSecond = 1e9;
constexpr double kPercent = 100.0;

// The ICD's table (docs/icd.md, "Bus load"): doc and code cannot disagree.
static_assert(WorstCaseFrameBits(0) == 55 && WorstCaseFrameBits(1) == 65 && WorstCaseFrameBits(2) == 75 &&
                  WorstCaseFrameBits(6) == 115 && WorstCaseFrameBits(8) == 135,
              "WorstCaseFrameBits must match docs/icd.md, \"Bus load\"");
}  // namespace

double LoadPercent(std::uint64_t bits, std::int64_t window_ns, double bitrate_bps) noexcept {
  if (window_ns <= 0 || !std::isfinite(bitrate_bps) || !(bitrate_bps > 0.0)) return 0.0;
  const double window_s = static_cast<double>(window_ns) / kNsPerSecond;
  return kPercent * static_cast<double>(bits) / (bitrate_bps * window_s);
}

bool BusLoadMeter::Add(const CanFrame& f) noexcept {
  if (f.error) return false;
  ++frames_;
  bits_ += WorstCaseFrameBits(f);
  return true;
}

BusLoad BusLoadMeter::Take(std::int64_t window_ns) noexcept {
  BusLoad l;
  l.window_ns = window_ns;
  l.frames = frames_;
  l.bits = bits_;
  l.load_pct = LoadPercent(bits_, window_ns, bitrate_bps_);
  frames_ = 0;
  bits_ = 0;
  return l;
}

}  // namespace hil::can
