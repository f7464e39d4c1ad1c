// CAN bus load: the worst-case length of a classic CAN frame with bit stuffing, and a meter that
// adds up the frames of a window (docs/icd.md (part 2, CAN), "Bus load (worst case, with bit
// stuffing)"). Pure: time comes in as arguments; nothing here allocates, reads a clock or throws.
#pragma once

#include <cstdint>

#include "config/params.hpp"
#include "interfaces/can/codec.hpp"

namespace hil::can {

// --- Frame length (Davis, Burns, Bril, Lukkien, "Controller Area Network (CAN) schedulability
// analysis: refuted, revisited and revised", Real-Time Systems 35 (2007), eq. (1)) ------------
//
// A frame with s data bytes is g + 8 s + 13 bits long plus at most floor((g + 8 s - 1) / 4) stuff
// bits: g bits of header and the CRC are subject to stuffing, 13 are not. For the 11-bit frames
// of the drive network (g = 34) that is the ICD's 47 + 8 DLC + floor((34 + 8 DLC - 1) / 4).

/// g of a standard frame: SOF 1, identifier 11, RTR 1, IDE 1, r0 1, DLC 4, CRC 15.
inline constexpr std::uint32_t kStuffedBitsStandard = 34;
/// g of an extended frame: SOF 1, identifier 11, SRR 1, IDE 1, identifier 18, RTR 1, r1 r0 2,
/// DLC 4, CRC 15.
inline constexpr std::uint32_t kStuffedBitsExtended = 54;
/// Bits never stuffed: CRC delimiter 1, ACK slot 1, ACK delimiter 1, EOF 7, interframe space 3.
inline constexpr std::uint32_t kUnstuffedBits = 13;
/// After the first stuff bit, the worst case (alternating runs of 5) inserts one every 4 bits.
inline constexpr std::uint32_t kBitsPerStuffBit = 4;
/// Data bytes of a classic frame at most; ISO 11898-1: a DLC of 9..15 also means 8 bytes.
inline constexpr std::uint8_t kMaxDataBytes = 8;
inline constexpr std::uint32_t kBitsPerByte = 8;

/// Bit rates of classic CAN, bit/s: the range of the can.bitrate_bps parameter.
inline constexpr double kMinBitRate_bps = config::CanParams::kMinBitRate_bps;
inline constexpr double kMaxBitRate_bps = config::CanParams::kMaxBitRate_bps;  ///< see kMinBitRate_bps

/// Worst-case length on the wire, bits, of a classic frame with `dlc` (clamped to 8: a DLC of
/// 9..15 carries 8 bytes, and anything larger is no valid DLC; the clamp is the longest frame,
/// so the load is never underestimated). A remote frame carries no data whatever its DLC.
/// Standard frames: DLC 0 -> 55, 1 -> 65, 2 -> 75, 6 -> 115, 8 -> 135 (the ICD's table).
constexpr std::uint32_t WorstCaseFrameBits(std::uint8_t dlc, bool extended = false, bool remote = false) noexcept {
  const std::uint32_t bytes = remote ? 0u : (dlc > kMaxDataBytes ? kMaxDataBytes : dlc);
  const std::uint32_t g = extended ? kStuffedBitsExtended : kStuffedBitsStandard;
  const std::uint32_t stuffed = g + kBitsPerByte * bytes;
  return stuffed + kUnstuffedBits + (stuffed - 1) / kBitsPerStuffBit;
}

/// WorstCaseFrameBits of a frame by its flags (kEffFlag: 29-bit identifier, kRtrFlag: remote).
/// 0 for an error frame: a controller's report, not a frame on the wire.
constexpr std::uint32_t WorstCaseFrameBits(const CanFrame& f) noexcept {
  if (f.error) return 0;
  return WorstCaseFrameBits(f.dlc, (f.id & kEffFlag) != 0, (f.id & kRtrFlag) != 0);
}

// --- The meter ---------------------------------------------------------------------------------

/// What a BusLoadMeter counted over one window.
struct BusLoad {
  std::int64_t window_ns = 0;  ///< the window's length, as given to Take
  std::uint64_t frames = 0;    ///< frames added (error frames not counted)
  std::uint64_t bits = 0;      ///< their WorstCaseFrameBits, summed
  double load_pct = 0.0;       ///< bits / (bitrate * window) * 100; 0 for a window <= 0
};

/// Adds up the frames seen on a bus (sent and received) and, once per window, turns them into a
/// load in percent of the bit rate. Not thread-safe: the caller serialises Add and Take.
class BusLoadMeter {
 public:
  /// `bitrate_bps` > 0 (config can.bitrate_bps, range-checked by the loader); a rate that is not
  /// finite and > 0 gives load_pct 0.
  explicit BusLoadMeter(double bitrate_bps) noexcept : bitrate_bps_(bitrate_bps) {}

  /// Counts one frame of the window; false (and nothing counted) for an error frame.
  bool Add(const CanFrame& f) noexcept;

  /// The window that ends now, `window_ns` long (the caller's time base: simulated time in
  /// lockstep, CLOCK_MONOTONIC in real time), and starts the next one (counts back to 0).
  BusLoad Take(std::int64_t window_ns) noexcept;

  /// The bit rate the load is a percentage of, bit/s.
  double bitrate_bps() const noexcept { return bitrate_bps_; }
  /// Frames counted since the last Take.
  std::uint64_t frames() const noexcept { return frames_; }
  /// Bits counted since the last Take.
  std::uint64_t bits() const noexcept { return bits_; }

 private:
  double bitrate_bps_;
  std::uint64_t frames_ = 0;
  std::uint64_t bits_ = 0;
};

/// Load in percent of `bitrate_bps` of `bits` sent in `window_ns`: bits / (bitrate * window) * 100;
/// 0 when the window is not > 0 or the bit rate is not finite and > 0.
double LoadPercent(std::uint64_t bits, std::int64_t window_ns, double bitrate_bps) noexcept;

}  // namespace hil::can
