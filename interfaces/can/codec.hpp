// Hand-written codec of the drive network described by interfaces/can/hil.dbc.
//
// Every message of the DBC has an encoder (physical values -> CanFrame) and the decoder turns a
// CanFrame back into one typed message. Encoders reject NaN and values outside the DBC's
// [min, max]; the decoder rejects a wrong DLC, an unknown COB-ID, an error frame and a raw value
// outside the DBC's range, each with a static reason string, and counts every rejection.
// Nothing here allocates, reads a clock or throws.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace hil::can {

/// One classic CAN frame. `id` is the 11-bit identifier, or the 29-bit one with kEffFlag set;
/// kRtrFlag marks a remote frame. For an error frame (`error` true) `id` holds the Linux
/// CAN_ERR_* class bits and `data` the error details (linux/can/error.h layout).
struct CanFrame {
  std::uint32_t id = 0;
  std::uint8_t dlc = 0;
  std::uint8_t data[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  bool error = false;
  std::int64_t stamp_ns = 0;  ///< receive (or send) time, ns since the Unix epoch or sim time
};

inline constexpr std::uint32_t kEffFlag = 0x80000000u;
inline constexpr std::uint32_t kRtrFlag = 0x40000000u;
inline constexpr std::uint32_t kSffMask = 0x7FFu;
inline constexpr std::uint32_t kEffMask = 0x1FFFFFFFu;

// Linux can_id flags (linux/can.h).
inline constexpr std::uint32_t kLinuxEffFlag = 0x80000000u;
inline constexpr std::uint32_t kLinuxRtrFlag = 0x40000000u;
inline constexpr std::uint32_t kLinuxErrFlag = 0x20000000u;

/// Linux can_id (with EFF/RTR/ERR flags) of a frame, and back.
std::uint32_t ToLinuxId(const CanFrame& f);
void FromLinuxId(std::uint32_t can_id, CanFrame& f);

// --- The network (see docs/icd.md (part 2, CAN)) ---------------------------------------------------------
inline constexpr int kNumDrives = 8;                 ///< T1..T4 = nodes 1..4, M1..M4 = nodes 5..8
inline constexpr std::uint8_t kMasterNodeId = 0x10;  ///< SPEED_CTRL
inline constexpr std::uint32_t kBitRate = 1000000;
inline constexpr std::uint32_t kCobNmt = 0x000;
inline constexpr std::uint32_t kCobSync = 0x080;
inline constexpr std::uint32_t kCobTime = 0x100;          ///< TIME, lockstep only (the rig's time master)
inline constexpr std::uint32_t kCobEmcy = 0x080;          ///< + node id
inline constexpr std::uint32_t kCobTpdo1 = 0x180;         ///< + node id
inline constexpr std::uint32_t kCobRpdo1 = 0x200;         ///< + node id
inline constexpr std::uint32_t kCobHeartbeat = 0x700;     ///< + node id
inline constexpr std::int64_t kSyncPeriodNs = 5'000'000;  ///< layer-3 period, 200 Hz
inline constexpr std::int64_t kHeartbeatPeriodNs = 100'000'000;
inline constexpr std::int64_t kHeartbeatTimeoutNs = 250'000'000;  ///< consumer timeout
inline constexpr std::int64_t kEmcyInhibitNs = 100'000'000;

/// Node name of a drive node id 1..8 ("T1".."M4"), "SPEED_CTRL" for the master, else "?".
const char* NodeName(std::uint8_t node_id);

// --- Scalings (identical to hil.dbc) -----------------------------------------------------------
inline constexpr double kValveFactor = 1e-5;  ///< V per bit, int32
inline constexpr double kValveMin = -10.0, kValveMax = 10.0;
inline constexpr double kSpeedFactor = 0.002;  ///< rad/s per bit, int16
inline constexpr double kSpeedMin = -50.0, kSpeedMax = 50.0;
inline constexpr double kPressureFactor = 1.0;  ///< Pa per bit, int32
inline constexpr double kPressureMin = -20e6, kPressureMax = 20e6;

// --- Messages ----------------------------------------------------------------------------------
enum class NmtCommandSpecifier : std::uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};

enum class NmtState : std::uint8_t {
  kBootUp = 0x00,  ///< sent once, on entering pre-operational after initialisation
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};

struct NmtCommand {
  NmtCommandSpecifier command = NmtCommandSpecifier::kStart;
  std::uint8_t node_id = 0;  ///< 0 = all nodes
};
struct Sync {
  bool has_counter = true;
  std::uint8_t counter = 1;  ///< 1..240
};
struct Emcy {
  std::uint8_t node_id = 1;
  std::uint16_t error_code = 0;
  std::uint8_t error_register = 0;
  std::uint8_t vendor_code = 0;
  std::uint32_t vendor_data = 0;
};
struct Rpdo1 {  ///< master -> drive
  std::uint8_t node_id = 1;
  double valve_v = 0.0;
  std::uint16_t control_word = 0;
};
struct Tpdo1 {  ///< drive -> master
  std::uint8_t node_id = 1;
  double speed_rad_s = 0.0;
  double pressure_pa = 0.0;
  std::uint16_t status_word = 0;
};
struct Heartbeat {
  std::uint8_t node_id = 1;
  NmtState state = NmtState::kBootUp;
};
/// CiA 301 TIME (TIME_OF_DAY): milliseconds after midnight and days since 1984-01-01. In
/// lockstep the simulator sends it after its frames of each step, stamped with the step's
/// simulated time from 0 (docs/icd.md, "Lockstep"): the controllers' master takes the frames
/// before it as the step's.
struct Time {
  std::uint32_t ms_after_midnight = 0;  ///< 0..86399999
  std::uint16_t days = 0;
};
inline constexpr std::uint32_t kMsPerDay = 86'400'000;
/// The TIME of a time in ns from 0 (ms resolution: the rest is dropped), and back.
Time TimeOfNs(std::int64_t ns);
std::int64_t NsOfTime(const Time& t);

// EMCY error codes used by the drives (CiA 301 / CiA 402 ranges).
inline constexpr std::uint16_t kEmcyErrorReset = 0x0000;
inline constexpr std::uint16_t kEmcyHeartbeatLost = 0x8130;  ///< life guard / heartbeat error
inline constexpr std::uint16_t kEmcyPdoLength = 0x8210;      ///< PDO not processed: length
inline constexpr std::uint16_t kEmcyPdoValue = 0x8240;       ///< vendor use: value out of range
inline constexpr std::uint16_t kEmcyDeviceGeneric = 0x1000;
// Error register bits (CiA 301 object 0x1001).
inline constexpr std::uint8_t kErrRegGeneric = 0x01;
inline constexpr std::uint8_t kErrRegCommunication = 0x10;

// --- Status ------------------------------------------------------------------------------------
enum class Status : std::uint8_t {
  kOk = 0,
  kNaN,         ///< encode: a value is NaN
  kOutOfRange,  ///< encode: value outside the DBC min/max; decode: raw value outside it
  kBadNodeId,   ///< node id outside 1..8 (or 0..127 for NMT)
  kBadEnum,     ///< command specifier / NMT state not defined
  kWrongDlc,
  kUnknownId,
  kErrorFrame,
  kRemoteFrame,
  kExtendedId,
};
const char* StatusName(Status s);

// --- Encoders: return kOk and fill `out` (stamp_ns left 0), or an error and leave `out` -------
Status Encode(const NmtCommand& m, CanFrame& out);
Status Encode(const Sync& m, CanFrame& out);
Status Encode(const Emcy& m, CanFrame& out);
Status Encode(const Rpdo1& m, CanFrame& out);
Status Encode(const Tpdo1& m, CanFrame& out);
Status Encode(const Heartbeat& m, CanFrame& out);
Status Encode(const Time& m, CanFrame& out);

// --- Decoder -----------------------------------------------------------------------------------
enum class MessageKind : std::uint8_t { kNone, kNmt, kSync, kEmcy, kRpdo1, kTpdo1, kHeartbeat, kTime };

/// One decoded frame: `kind` says which member is valid.
struct Message {
  MessageKind kind = MessageKind::kNone;
  NmtCommand nmt;
  Sync sync;
  Emcy emcy;
  Rpdo1 rpdo1;
  Tpdo1 tpdo1;
  Heartbeat heartbeat;
  Time time;
  std::int64_t stamp_ns = 0;
};

struct DecodeResult {
  Status status = Status::kOk;
  const char* reason = "";  ///< static text; "" when ok
  bool ok() const { return status == Status::kOk; }
};

/// Counters of a Decoder: one per rejection reason.
struct DecodeCounters {
  std::uint64_t decoded = 0;
  std::uint64_t wrong_dlc = 0;
  std::uint64_t unknown_id = 0;
  std::uint64_t out_of_range = 0;
  std::uint64_t error_frames = 0;
  std::uint64_t other = 0;  ///< remote frames, extended ids, bad enum values
  std::uint64_t rejected() const { return wrong_dlc + unknown_id + out_of_range + error_frames + other; }
};

/// Stateless decode (no counting).
DecodeResult Decode(const CanFrame& frame, Message& out);

/// Decode with counters.
class Decoder {
 public:
  DecodeResult Decode(const CanFrame& frame, Message& out);
  const DecodeCounters& counters() const { return counters_; }
  void Reset() { counters_ = {}; }

 private:
  DecodeCounters counters_;
};

// --- Error frames (Linux linux/can/error.h layout) ---------------------------------------------
inline constexpr std::uint32_t kErrTxTimeout = 0x001;
inline constexpr std::uint32_t kErrLostArb = 0x002;
inline constexpr std::uint32_t kErrCrtl = 0x004;
inline constexpr std::uint32_t kErrProt = 0x008;
inline constexpr std::uint32_t kErrTrx = 0x010;
inline constexpr std::uint32_t kErrAck = 0x020;
inline constexpr std::uint32_t kErrBusOff = 0x040;
inline constexpr std::uint32_t kErrBusError = 0x080;
inline constexpr std::uint32_t kErrRestarted = 0x100;
// data[1] of a controller problem
inline constexpr std::uint8_t kErrCrtlRxOverflow = 0x01;
inline constexpr std::uint8_t kErrCrtlTxOverflow = 0x02;
inline constexpr std::uint8_t kErrCrtlRxWarning = 0x04;
inline constexpr std::uint8_t kErrCrtlTxWarning = 0x08;
inline constexpr std::uint8_t kErrCrtlRxPassive = 0x10;
inline constexpr std::uint8_t kErrCrtlTxPassive = 0x20;
inline constexpr std::uint8_t kErrCrtlActive = 0x40;

struct ErrorFrameInfo {
  bool bus_off = false;
  bool restarted = false;
  bool controller_problem = false;
  bool error_passive = false;
  bool error_warning = false;
  bool overflow = false;
  bool protocol_violation = false;
  bool no_ack = false;
  bool tx_timeout = false;
  bool lost_arbitration = false;
  bool transceiver = false;
  bool bus_error = false;
  std::uint8_t tx_errors = 0;  ///< data[6]
  std::uint8_t rx_errors = 0;  ///< data[7]
};

/// Decodes the class bits and details of an error frame.
ErrorFrameInfo DecodeErrorFrame(const CanFrame& frame);
/// Writes a short human-readable description ("bus-off, controller: tx-passive, ...") into buf
/// (always NUL-terminated); returns buf.
const char* DescribeErrorFrame(const CanFrame& frame, char* buf, std::size_t size);

// --- Rate limiting of a babbling node -----------------------------------------------------------
/// Counts frames per COB-ID (11-bit) over fixed windows; a frame beyond `max_per_window` in one
/// window is refused (and counted). Fixed storage, no allocation.
class RateLimiter {
 public:
  RateLimiter(std::int64_t window_ns, std::uint32_t max_per_window) : window_ns_(window_ns), max_(max_per_window) {}
  /// True if the frame may pass.
  bool Admit(std::uint32_t id, std::int64_t now_ns);
  std::uint64_t refused() const { return refused_; }
  /// The id refused most recently (0xFFFFFFFF if none).
  std::uint32_t last_refused_id() const { return last_refused_id_; }

 private:
  std::int64_t window_ns_;
  std::uint32_t max_;
  std::int64_t window_start_ = INT64_MIN;
  std::array<std::uint16_t, 2048> counts_{};
  std::uint64_t refused_ = 0;
  std::uint32_t last_refused_id_ = 0xFFFFFFFFu;
};

}  // namespace hil::can
