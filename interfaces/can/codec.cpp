// Codec of hil.dbc: see codec.hpp. All signals are little-endian (Intel), as in CANopen.
#include "interfaces/can/codec.hpp"

#include "config/params.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

namespace hil::can {
namespace {

void Put16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void Put32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint16_t Get16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
std::uint32_t Get32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

bool ValidDrive(std::uint8_t node) { return node >= 1 && node <= kNumDrives; }

// Physical -> raw with the DBC range check. NaN and out-of-range are rejected.
Status ToRaw(double v, double factor, double lo, double hi, std::int32_t& raw) {
  if (std::isnan(v)) return Status::kNaN;
  if (!(v >= lo && v <= hi)) return Status::kOutOfRange;
  raw = static_cast<std::int32_t>(std::lround(v / factor));
  return Status::kOk;
}

bool ValidCs(std::uint8_t cs) { return cs == 0x01 || cs == 0x02 || cs == 0x80 || cs == 0x81 || cs == 0x82; }
bool ValidState(std::uint8_t s) { return s == 0x00 || s == 0x04 || s == 0x05 || s == 0x7F; }

void Start(CanFrame& f, std::uint32_t id, std::uint8_t dlc) {
  f.id = id;
  f.dlc = dlc;
  f.error = false;
  f.stamp_ns = 0;
  std::memset(f.data, 0, sizeof f.data);
}

DecodeResult Fail(Status s, const char* reason) { return DecodeResult{s, reason}; }

}  // namespace

std::uint32_t ToLinuxId(const CanFrame& f) {
  if (f.error) return kLinuxErrFlag | (f.id & kEffMask);
  std::uint32_t id = (f.id & kEffFlag) ? (kLinuxEffFlag | (f.id & kEffMask)) : (f.id & kSffMask);
  if (f.id & kRtrFlag) id |= kLinuxRtrFlag;
  return id;
}

void FromLinuxId(std::uint32_t can_id, CanFrame& f) {
  f.error = (can_id & kLinuxErrFlag) != 0;
  if (f.error) {
    f.id = can_id & kEffMask;
    return;
  }
  f.id = (can_id & kLinuxEffFlag) ? (kEffFlag | (can_id & kEffMask)) : (can_id & kSffMask);
  if (can_id & kLinuxRtrFlag) f.id |= kRtrFlag;
}

const char* NodeName(std::uint8_t node_id) {
  if (ValidDrive(node_id)) return config::kCableNames[node_id - 1u];
  if (node_id == kMasterNodeId) return "SPEED_CTRL";
  return "?";
}

const char* StatusName(Status s) {
  switch (s) {
    case Status::kOk:
      return "ok";
    case Status::kNaN:
      return "NaN";
    case Status::kOutOfRange:
      return "out of range";
    case Status::kBadNodeId:
      return "bad node id";
    case Status::kBadEnum:
      return "undefined enumeration value";
    case Status::kWrongDlc:
      return "wrong DLC";
    case Status::kUnknownId:
      return "unknown id";
    case Status::kErrorFrame:
      return "error frame";
    case Status::kRemoteFrame:
      return "remote frame";
    case Status::kExtendedId:
      return "extended id";
  }
  return "?";
}

Status Encode(const NmtCommand& m, CanFrame& out) {
  const auto cs = static_cast<std::uint8_t>(m.command);
  if (!ValidCs(cs)) return Status::kBadEnum;
  if (m.node_id > 127) return Status::kBadNodeId;
  Start(out, kCobNmt, 2);
  out.data[0] = cs;
  out.data[1] = m.node_id;
  return Status::kOk;
}

Status Encode(const Sync& m, CanFrame& out) {
  if (!m.has_counter) {
    Start(out, kCobSync, 0);
    return Status::kOk;
  }
  if (m.counter < 1 || m.counter > 240) return Status::kOutOfRange;
  Start(out, kCobSync, 1);
  out.data[0] = m.counter;
  return Status::kOk;
}

Status Encode(const Emcy& m, CanFrame& out) {
  if (!ValidDrive(m.node_id)) return Status::kBadNodeId;
  Start(out, kCobEmcy + m.node_id, 8);
  Put16(out.data, m.error_code);
  out.data[2] = m.error_register;
  out.data[3] = m.vendor_code;
  Put32(out.data + 4, m.vendor_data);
  return Status::kOk;
}

Status Encode(const Rpdo1& m, CanFrame& out) {
  if (!ValidDrive(m.node_id)) return Status::kBadNodeId;
  std::int32_t raw = 0;
  if (Status s = ToRaw(m.valve_v, kValveFactor, kValveMin, kValveMax, raw); s != Status::kOk) return s;
  Start(out, kCobRpdo1 + m.node_id, 6);
  Put32(out.data, static_cast<std::uint32_t>(raw));
  Put16(out.data + 4, m.control_word);
  return Status::kOk;
}

Status Encode(const Tpdo1& m, CanFrame& out) {
  if (!ValidDrive(m.node_id)) return Status::kBadNodeId;
  std::int32_t speed = 0, pressure = 0;
  if (Status s = ToRaw(m.speed_rad_s, kSpeedFactor, kSpeedMin, kSpeedMax, speed); s != Status::kOk) return s;
  if (Status s = ToRaw(m.pressure_pa, kPressureFactor, kPressureMin, kPressureMax, pressure); s != Status::kOk)
    return s;
  Start(out, kCobTpdo1 + m.node_id, 8);
  Put16(out.data, static_cast<std::uint16_t>(static_cast<std::int16_t>(speed)));
  Put32(out.data + 2, static_cast<std::uint32_t>(pressure));
  Put16(out.data + 6, m.status_word);
  return Status::kOk;
}

Status Encode(const Heartbeat& m, CanFrame& out) {
  if (!ValidDrive(m.node_id) && m.node_id != kMasterNodeId) return Status::kBadNodeId;
  const auto st = static_cast<std::uint8_t>(m.state);
  if (!ValidState(st)) return Status::kBadEnum;
  Start(out, kCobHeartbeat + m.node_id, 1);
  out.data[0] = st;
  return Status::kOk;
}

Status Encode(const Time& m, CanFrame& out) {
  if (m.ms_after_midnight >= kMsPerDay) return Status::kOutOfRange;
  Start(out, kCobTime, 6);
  Put32(out.data, m.ms_after_midnight);  // 28 bits; the 4 above are reserved (0)
  Put16(out.data + 4, m.days);
  return Status::kOk;
}

Time TimeOfNs(std::int64_t ns) {
  const std::int64_t ms = ns < 0 ? 0 : ns / 1'000'000;
  return Time{static_cast<std::uint32_t>(ms % kMsPerDay), static_cast<std::uint16_t>(ms / kMsPerDay)};
}

std::int64_t NsOfTime(const Time& t) {
  return (static_cast<std::int64_t>(t.days) * kMsPerDay + t.ms_after_midnight) * 1'000'000;
}

DecodeResult Decode(const CanFrame& f, Message& out) {
  out.kind = MessageKind::kNone;
  out.stamp_ns = f.stamp_ns;
  if (f.error) return Fail(Status::kErrorFrame, "error frame");
  if (f.id & kRtrFlag) return Fail(Status::kRemoteFrame, "remote frame (RTR) not used on this network");
  if (f.id & kEffFlag) return Fail(Status::kExtendedId, "29-bit identifier not used on this network");
  if (f.dlc > 8) return Fail(Status::kWrongDlc, "DLC greater than 8");
  const std::uint32_t id = f.id & kSffMask;
  const std::uint32_t fn = id & 0x780;  // CANopen function code
  const auto node = static_cast<std::uint8_t>(id & 0x7F);
  const std::uint8_t* d = f.data;

  if (id == kCobNmt) {
    if (f.dlc != 2) return Fail(Status::kWrongDlc, "NMT: DLC must be 2");
    if (!ValidCs(d[0])) return Fail(Status::kBadEnum, "NMT: undefined command specifier");
    if (d[1] > 127) return Fail(Status::kOutOfRange, "NMT: node id above 127");
    out.kind = MessageKind::kNmt;
    out.nmt = NmtCommand{static_cast<NmtCommandSpecifier>(d[0]), d[1]};
    return {};
  }
  if (id == kCobSync) {
    if (f.dlc == 0) {
      out.kind = MessageKind::kSync;
      out.sync = Sync{false, 0};
      return {};
    }
    if (f.dlc != 1) return Fail(Status::kWrongDlc, "SYNC: DLC must be 0 or 1");
    if (d[0] < 1 || d[0] > 240) return Fail(Status::kOutOfRange, "SYNC: counter outside 1..240");
    out.kind = MessageKind::kSync;
    out.sync = Sync{true, d[0]};
    return {};
  }
  if (id == kCobTime) {
    if (f.dlc != 6) return Fail(Status::kWrongDlc, "TIME: DLC must be 6");
    const std::uint32_t word = Get32(d);
    if ((word >> 28) != 0) return Fail(Status::kOutOfRange, "TIME: reserved bits set");
    if (word >= kMsPerDay) return Fail(Status::kOutOfRange, "TIME: milliseconds after midnight above 86399999");
    out.kind = MessageKind::kTime;
    out.time = Time{word, Get16(d + 4)};
    return {};
  }
  if (fn == kCobEmcy && ValidDrive(node)) {
    if (f.dlc != 8) return Fail(Status::kWrongDlc, "EMCY: DLC must be 8");
    out.kind = MessageKind::kEmcy;
    out.emcy = Emcy{node, Get16(d), d[2], d[3], Get32(d + 4)};
    return {};
  }
  if (fn == kCobRpdo1 && ValidDrive(node)) {
    if (f.dlc != 6) return Fail(Status::kWrongDlc, "RPDO1: DLC must be 6");
    const auto raw = static_cast<std::int32_t>(Get32(d));
    const double v = raw * kValveFactor;
    if (v < kValveMin || v > kValveMax) return Fail(Status::kOutOfRange, "RPDO1: valve command outside -10..10 V");
    out.kind = MessageKind::kRpdo1;
    out.rpdo1 = Rpdo1{node, v, Get16(d + 4)};
    return {};
  }
  if (fn == kCobTpdo1 && ValidDrive(node)) {
    if (f.dlc != 8) return Fail(Status::kWrongDlc, "TPDO1: DLC must be 8");
    const double w = static_cast<std::int16_t>(Get16(d)) * kSpeedFactor;
    const double p = static_cast<std::int32_t>(Get32(d + 2)) * kPressureFactor;
    if (w < kSpeedMin || w > kSpeedMax) return Fail(Status::kOutOfRange, "TPDO1: motor speed outside -50..50 rad/s");
    if (p < kPressureMin || p > kPressureMax)
      return Fail(Status::kOutOfRange, "TPDO1: load pressure outside -20..20 MPa");
    out.kind = MessageKind::kTpdo1;
    out.tpdo1 = Tpdo1{node, w, p, Get16(d + 6)};
    return {};
  }
  if (fn == kCobHeartbeat && (ValidDrive(node) || node == kMasterNodeId)) {
    if (f.dlc != 1) return Fail(Status::kWrongDlc, "heartbeat: DLC must be 1");
    if (!ValidState(d[0])) return Fail(Status::kBadEnum, "heartbeat: undefined NMT state");
    out.kind = MessageKind::kHeartbeat;
    out.heartbeat = Heartbeat{node, static_cast<NmtState>(d[0])};
    return {};
  }
  return Fail(Status::kUnknownId, "identifier not in hil.dbc");
}

DecodeResult Decoder::Decode(const CanFrame& frame, Message& out) {
  const DecodeResult r = hil::can::Decode(frame, out);
  switch (r.status) {
    case Status::kOk:
      ++counters_.decoded;
      break;
    case Status::kWrongDlc:
      ++counters_.wrong_dlc;
      break;
    case Status::kUnknownId:
      ++counters_.unknown_id;
      break;
    case Status::kOutOfRange:
      ++counters_.out_of_range;
      break;
    case Status::kErrorFrame:
      ++counters_.error_frames;
      break;
    default:
      ++counters_.other;
      break;
  }
  return r;
}

ErrorFrameInfo DecodeErrorFrame(const CanFrame& f) {
  ErrorFrameInfo e;
  const std::uint32_t c = f.id & kEffMask;
  e.tx_timeout = c & kErrTxTimeout;
  e.lost_arbitration = c & kErrLostArb;
  e.controller_problem = c & kErrCrtl;
  e.protocol_violation = c & kErrProt;
  e.transceiver = c & kErrTrx;
  e.no_ack = c & kErrAck;
  e.bus_off = c & kErrBusOff;
  e.bus_error = c & kErrBusError;
  e.restarted = c & kErrRestarted;
  if (e.controller_problem) {
    const std::uint8_t d1 = f.data[1];
    e.overflow = d1 & (kErrCrtlRxOverflow | kErrCrtlTxOverflow);
    e.error_warning = d1 & (kErrCrtlRxWarning | kErrCrtlTxWarning);
    e.error_passive = d1 & (kErrCrtlRxPassive | kErrCrtlTxPassive);
  }
  e.tx_errors = f.data[6];
  e.rx_errors = f.data[7];
  return e;
}

const char* DescribeErrorFrame(const CanFrame& f, char* buf, std::size_t size) {
  if (size == 0) return buf;
  const ErrorFrameInfo e = DecodeErrorFrame(f);
  std::size_t n = 0;
  buf[0] = '\0';
  auto add = [&](const char* s) {
    if (n >= size - 1) return;
    const int w = std::snprintf(buf + n, size - n, "%s%s", n ? ", " : "", s);
    if (w > 0) n += static_cast<std::size_t>(w) < size - n ? static_cast<std::size_t>(w) : size - 1 - n;
  };
  if (e.bus_off) add("bus-off");
  if (e.restarted) add("controller restarted");
  if (e.controller_problem) {
    add("controller problem");
    if (e.overflow) add("buffer overflow");
    if (e.error_warning) add("error warning");
    if (e.error_passive) add("error passive");
    if (f.data[1] & kErrCrtlActive) add("back to error active");
  }
  if (e.protocol_violation) add("protocol violation");
  if (e.no_ack) add("no ACK");
  if (e.tx_timeout) add("TX timeout");
  if (e.lost_arbitration) add("lost arbitration");
  if (e.transceiver) add("transceiver");
  if (e.bus_error) add("bus error");
  if (n == 0) add("error frame (no class bits)");
  return buf;
}

bool RateLimiter::Admit(std::uint32_t id, std::int64_t now_ns) {
  if (window_start_ == INT64_MIN || now_ns - window_start_ >= window_ns_ || now_ns < window_start_) {
    window_start_ = now_ns;
    counts_.fill(0);
  }
  std::uint16_t& c = counts_[id & kSffMask];
  if (c >= max_) {
    ++refused_;
    last_refused_id_ = id;
    return false;
  }
  ++c;
  return true;
}

}  // namespace hil::can
