// Helper program of the CAN unit tests (driven by can_dbc_check.py and can_log_check.py):
//   can_dbc_tool encode FILE   encodes every message of hil.dbc at min, max and typical values
//                              and writes "ID DLC DATA name=value ..." lines (physical values
//                              as the C++ codec meant them)
//   can_dbc_tool decode FILE   reads "ID DLC DATA" lines, decodes each with the C++ codec and
//                              prints "ID ok name=value ..." or "ID error REASON"
//   can_dbc_tool log FILE      writes a candump -l log of a nominal cycle plus edge frames and
//                              prints the same frames as "ID DLC DATA FLAGS STAMP_NS" lines
//   can_dbc_tool listen URI FILE N SECONDS
//                              the project's CAN reader: opens the bus by URI (interfaces/can/
//                              bus.hpp), prints READY, logs every frame it receives to FILE
//                              (candump -l) until N frames or SECONDS have passed; exit 0 when
//                              N frames came (the VM stage replays a recording with canplayer)
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <chrono>
#include <cstdlib>

#include "interfaces/can/bus.hpp"
#include "interfaces/can/candump_log.hpp"
#include "interfaces/can/codec.hpp"
#include "interfaces/time/deadline.hpp"

using namespace hil::can;

namespace {

struct Named {
  std::string name;
  double value;
};

std::vector<Named> Signals(const Message& m) {
  std::vector<Named> s;
  switch (m.kind) {
    case MessageKind::kNmt:
      s = {{"NMT_CommandSpecifier", static_cast<double>(m.nmt.command)},
           {"NMT_NodeId", static_cast<double>(m.nmt.node_id)}};
      break;
    case MessageKind::kSync:
      if (m.sync.has_counter) s = {{"SYNC_Counter", static_cast<double>(m.sync.counter)}};
      break;
    case MessageKind::kEmcy: {
      const std::string n = NodeName(m.emcy.node_id);
      s = {{"ErrorCode_" + n, static_cast<double>(m.emcy.error_code)},
           {"ErrorRegister_" + n, static_cast<double>(m.emcy.error_register)},
           {"VendorCode_" + n, static_cast<double>(m.emcy.vendor_code)},
           {"VendorData_" + n, static_cast<double>(m.emcy.vendor_data)}};
      break;
    }
    case MessageKind::kRpdo1: {
      const std::string n = NodeName(m.rpdo1.node_id);
      s = {{"ValveCmd_" + n, m.rpdo1.valve_v}, {"ControlWord_" + n, static_cast<double>(m.rpdo1.control_word)}};
      break;
    }
    case MessageKind::kTpdo1: {
      const std::string n = NodeName(m.tpdo1.node_id);
      s = {{"MotorSpeed_" + n, m.tpdo1.speed_rad_s},
           {"LoadPressure_" + n, m.tpdo1.pressure_pa},
           {"StatusWord_" + n, static_cast<double>(m.tpdo1.status_word)}};
      break;
    }
    case MessageKind::kHeartbeat: {
      const std::string n = NodeName(m.heartbeat.node_id);
      s = {{"NmtState_" + n, static_cast<double>(m.heartbeat.state)}};
      break;
    }
    case MessageKind::kTime:
      s = {{"TIME_Milliseconds", static_cast<double>(m.time.ms_after_midnight)},
           {"TIME_Days", static_cast<double>(m.time.days)}};
      break;
    default:
      break;
  }
  return s;
}

void PrintFrame(std::FILE* out, const CanFrame& f) {
  std::fprintf(out, "%03" PRIX32 " %u ", f.id, f.dlc);
  for (int i = 0; i < f.dlc; ++i) std::fprintf(out, "%02X", f.data[i]);
  if (f.dlc == 0) std::fprintf(out, "-");
}

template <class M>
void Emit(std::FILE* out, const M& msg, int& count) {
  CanFrame f;
  if (Encode(msg, f) != Status::kOk) {
    std::fprintf(stderr, "encode failed unexpectedly\n");
    std::exit(2);
  }
  Message m;
  if (!Decode(f, m).ok()) {
    std::fprintf(stderr, "decode of own frame failed\n");
    std::exit(2);
  }
  // Report the value the encoder was given, not the round trip, so the DBC check sees the
  // codec's scaling errors too.
  Message given = m;
  if constexpr (std::is_same_v<M, Rpdo1>) given.rpdo1 = msg;
  if constexpr (std::is_same_v<M, Tpdo1>) given.tpdo1 = msg;
  PrintFrame(out, f);
  for (const Named& s : Signals(given)) std::fprintf(out, " %s=%.17g", s.name.c_str(), s.value);
  std::fprintf(out, "\n");
  ++count;
}

int EncodeAll(const char* path) {
  std::FILE* out = std::fopen(path, "w");
  if (!out) return 2;
  int n = 0;
  for (auto cs : {NmtCommandSpecifier::kStart, NmtCommandSpecifier::kStop, NmtCommandSpecifier::kEnterPreOperational,
                  NmtCommandSpecifier::kResetNode, NmtCommandSpecifier::kResetCommunication})
    for (std::uint8_t node : {0, 1, 8, 127}) Emit(out, NmtCommand{cs, node}, n);
  for (std::uint8_t c : {1, 2, 120, 240}) Emit(out, Sync{true, c}, n);
  for (std::int64_t t_ns : {0LL, 5'000'000LL, 1'380'000'000'000LL, 86'399'999'000'000LL, 86'400'000'000'000LL,
                            5'662'310'399'999'000'000LL})  // the last: day 65535, 23:59:59.999
    Emit(out, TimeOfNs(t_ns), n);
  for (std::uint8_t node = 1; node <= kNumDrives; ++node) {
    for (double v : {kValveMin, kValveMax, 0.0, 0.05, -0.0731, 1e-5, -1e-5, 0.099999})
      for (std::uint16_t cw : {0, 1, 65535}) Emit(out, Rpdo1{node, v, cw}, n);
    for (double w : {kSpeedMin, kSpeedMax, 0.0, 12.346, -44.9})
      for (double p : {kPressureMin, kPressureMax, 0.0, 7.5e6, -14.999999e6})
        Emit(out, Tpdo1{node, w, p, static_cast<std::uint16_t>(node * 4097)}, n);
    Emit(out, Tpdo1{node, 0.0, 0.0, 65535}, n);
    Emit(out, Emcy{node, 0, 0, 0, 0}, n);
    Emit(out, Emcy{node, 65535, 255, 255, 4294967295u}, n);
    Emit(out, Emcy{node, kEmcyHeartbeatLost, 0x11, 3, 0x10}, n);
    for (auto st : {NmtState::kBootUp, NmtState::kStopped, NmtState::kOperational, NmtState::kPreOperational})
      Emit(out, Heartbeat{node, st}, n);
  }
  for (auto st : {NmtState::kBootUp, NmtState::kOperational}) Emit(out, Heartbeat{kMasterNodeId, st}, n);
  std::fclose(out);
  std::printf("encoded %d frames\n", n);
  return 0;
}

int DecodeAll(const char* path) {
  std::FILE* in = std::fopen(path, "r");
  if (!in) return 2;
  char line[256];
  while (std::fgets(line, sizeof line, in)) {
    unsigned id = 0, dlc = 0;
    char hex[64] = {0};
    if (std::sscanf(line, "%x %u %63s", &id, &dlc, hex) != 3) continue;
    CanFrame f;
    f.id = id;
    f.dlc = static_cast<std::uint8_t>(dlc);
    for (unsigned i = 0; i < dlc && i < 8 && 2 * i + 1 < std::strlen(hex); ++i) {
      unsigned b = 0;
      std::sscanf(hex + 2 * i, "%2x", &b);
      f.data[i] = static_cast<std::uint8_t>(b);
    }
    Message m;
    const DecodeResult r = Decode(f, m);
    std::printf("%03X ", id);
    if (!r.ok()) {
      std::printf("error %s\n", r.reason);
      continue;
    }
    std::printf("ok");
    for (const Named& s : Signals(m)) std::printf(" %s=%.17g", s.name.c_str(), s.value);
    std::printf("\n");
  }
  std::fclose(in);
  return 0;
}

int WriteLog(const char* path) {
  CandumpLogger log;
  std::string err;
  if (!log.Open(path, err)) {
    std::fprintf(stderr, "%s\n", err.c_str());
    return 2;
  }
  std::vector<CanFrame> frames;
  std::int64_t t = 1700000000123456000;
  auto add = [&](CanFrame f) {
    f.stamp_ns = t;
    t += 37000;  // 37 us apart
    frames.push_back(f);
  };
  CanFrame f;
  Encode(Sync{true, 7}, f);
  add(f);
  for (std::uint8_t n = 1; n <= kNumDrives; ++n) {
    Encode(Tpdo1{n, 3.5 * n - 14, -1.2e6 * n + 5e6, 0x0003}, f);
    add(f);
  }
  for (std::uint8_t n = 1; n <= kNumDrives; ++n) {
    Encode(Rpdo1{n, 0.0123 * n - 0.05, 0x0001}, f);
    add(f);
  }
  Encode(Heartbeat{kMasterNodeId, NmtState::kOperational}, f);
  add(f);
  Encode(Sync{false, 0}, f);  // DLC 0
  add(f);
  CanFrame eff;
  eff.id = kEffFlag | 0x1ABCDEF0;
  eff.dlc = 3;
  eff.data[0] = 0xDE;
  eff.data[1] = 0xAD;
  eff.data[2] = 0x01;
  add(eff);
  CanFrame rtr;
  rtr.id = kRtrFlag | 0x701;
  rtr.dlc = 0;
  add(rtr);
  CanFrame err_frame;
  err_frame.error = true;
  err_frame.id = kErrBusOff | kErrCrtl;
  err_frame.dlc = 8;
  err_frame.data[1] = kErrCrtlTxPassive;
  add(err_frame);
  CanFrame bus_error;
  bus_error.error = true;
  bus_error.id = kErrBusError | kErrProt;
  bus_error.dlc = 8;
  bus_error.data[2] = 0x08;
  add(bus_error);
  for (const CanFrame& x : frames) log.Write(x, "vcan0");
  log.Close();
  for (const CanFrame& x : frames) {
    std::printf("%08X %u ", x.id, x.dlc);
    for (int i = 0; i < x.dlc; ++i) std::printf("%02X", x.data[i]);
    if (x.dlc == 0) std::printf("-");
    std::printf(" %s%s%s %" PRId64 "\n", (x.id & kEffFlag) ? "E" : "-", (x.id & kRtrFlag) ? "R" : "-",
                x.error ? "X" : "-", x.stamp_ns);
  }
  return 0;
}

int Listen(const char* uri, const char* file, long n, long seconds) {
  OpenResult r = OpenBus(uri);
  if (!r.bus) {
    std::fprintf(stderr, "listen: %s\n", r.error.c_str());
    return 2;
  }
  CandumpLogger log;
  std::string error;
  if (!log.Open(file, error)) {
    std::fprintf(stderr, "listen: %s\n", error.c_str());
    return 2;
  }
  std::printf("READY\n");
  std::fflush(stdout);
  const hil::time::Deadline deadline{std::chrono::seconds(seconds)};
  long got = 0;
  CanFrame f;
  while (got < n && r.bus->ReceiveUntil(f, deadline)) {
    log.Write(f, r.bus->name());
    ++got;
  }
  log.Close();
  std::printf("RECEIVED %ld of %ld\n", got, n);
  return got == n ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 6 && std::string(argv[1]) == "listen")
    return Listen(argv[2], argv[3], std::atol(argv[4]), std::atol(argv[5]));
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s encode|decode|log FILE, or %s listen URI FILE N SECONDS\n", argv[0], argv[0]);
    return 2;
  }
  const std::string mode = argv[1];
  if (mode == "encode") return EncodeAll(argv[2]);
  if (mode == "decode") return DecodeAll(argv[2]);
  if (mode == "log") return WriteLog(argv[2]);
  std::fprintf(stderr, "unknown mode %s\n", argv[1]);
  return 2;
}
