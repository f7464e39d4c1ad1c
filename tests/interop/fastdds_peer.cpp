// The Fast DDS 2.9 peer of the interop test: an independent DDS implementation, built from the
// same idl/hil.idl by fastddsgen, on loopback UDP only.
//
//   hil_fastdds_peer receive-all DOMAIN TIMEOUT_S
//       subscribes to every hil topic, checks every field of the first sample of each against
//       expected.hpp; exit 0 when all ten match, 1 on a mismatch, 2 at the timeout.
//   hil_fastdds_peer send-command DOMAIN TIMEOUT_S
//       publishes a MissionCommand (kPeerCmd*) every 50 ms until a MissionAck with its
//       command_id arrives (exit 0) or the timeout (exit 2).
// Exit 3: bad arguments or a Fast DDS entity could not be created.
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "hil.h"
#include "hilPubSubTypes.h"
#include "tests/interop/expected.hpp"

using namespace eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
namespace x = hil::interop;

namespace {

int g_mismatches = 0;

void Mismatch(const char* topic, const std::string& field, const std::string& got) {
  std::fprintf(stderr, "MISMATCH %s.%s: got %s\n", topic, field.c_str(), got.c_str());
  ++g_mismatches;
}

template <typename A, typename B>
void Eq(const char* topic, const std::string& field, const A& got, const B& want) {
  if (!(got == static_cast<A>(want))) {
    if constexpr (std::is_arithmetic_v<A> || std::is_enum_v<A>)
      Mismatch(topic, field, std::to_string(static_cast<long double>(got)));
    else Mismatch(topic, field, "?");
  }
}
void EqStr(const char* topic, const char* field, const char* got, const char* want) {
  if (std::strcmp(got, want) != 0) Mismatch(topic, field, std::string("'") + got + "'");
}
template <std::size_t N>
void EqElems(const char* topic, const char* field, const std::array<double, N>& got, double base) {
  for (std::size_t i = 0; i < N; ++i)
    Eq(topic, std::string(field) + "[" + std::to_string(i) + "]", got[i], x::Elem(base, static_cast<int>(i)));
}
template <typename T>
void EqStamp(const char* topic, const T& s) {
  Eq(topic, "seq", s.seq(), x::kSeq);
  Eq(topic, "sample_time_ns", s.sample_time_ns(), x::kSampleTimeNs);
  Eq(topic, "publish_time_ns", s.publish_time_ns(), x::kPublishTimeNs);
}

void Check(const hil::SensorReadings& s) {
  const char* t = "SensorReadings";
  EqStamp(t, s);
  EqElems(t, "depth_m", s.depth_m(), x::kSrDepth);
  Eq(t, "heel_rad", s.heel_rad(), x::kSrHeel);
  Eq(t, "trim_rad", s.trim_rad(), x::kSrTrim);
  Eq(t, "out_of_range_flags", s.out_of_range_flags(), x::kSrFlags);
}
void Check(const hil::GroundTruth& s) {
  const char* t = "GroundTruth";
  EqStamp(t, s);
  Eq(t, "depth_m", s.depth_m(), x::kGtDepth);
  Eq(t, "heel_rad", s.heel_rad(), x::kGtHeel);
  Eq(t, "trim_rad", s.trim_rad(), x::kGtTrim);
  Eq(t, "depth_rate_m_per_s", s.depth_rate_m_per_s(), x::kGtDepthRate);
  Eq(t, "heel_rate_rad_per_s", s.heel_rate_rad_per_s(), x::kGtHeelRate);
  Eq(t, "trim_rate_rad_per_s", s.trim_rate_rad_per_s(), x::kGtTrimRate);
  EqElems(t, "cable_tension_n", s.cable_tension_n(), x::kGtTension);
  EqElems(t, "cable_length_m", s.cable_length_m(), x::kGtLength);
  EqElems(t, "winch_speed_m_per_min", s.winch_speed_m_per_min(), x::kGtSpeed);
  EqElems(t, "load_pressure_pa", s.load_pressure_pa(), x::kGtPressure);
}
void Check(const hil::WinchSpeedInstructions& s) {
  const char* t = "WinchSpeedInstructions";
  EqStamp(t, s);
  EqElems(t, "speed_m_per_min", s.speed_m_per_min(), x::kWiSpeed);
  Eq(t, "ideal_speed_m_per_min", s.ideal_speed_m_per_min(), x::kWiIdeal);
  Eq(t, "mooring_ideal_speed_m_per_min", s.mooring_ideal_speed_m_per_min(), x::kWiMooring);
  Eq(t, "planned_depth_m", s.planned_depth_m(), x::kWiPlanned);
  Eq(t, "phase", static_cast<int>(s.phase()), x::kWiPhase);
  Eq(t, "adjusting_attitude", s.adjusting_attitude(), true);
}
void Check(const hil::WinchStates& s) {
  const char* t = "WinchStates";
  EqStamp(t, s);
  EqElems(t, "speed_rad_per_s", s.speed_rad_per_s(), x::kWsRad);
  EqElems(t, "speed_m_per_min", s.speed_m_per_min(), x::kWsMpm);
  EqElems(t, "load_pressure_pa", s.load_pressure_pa(), x::kWsPressure);
  EqElems(t, "valve_v", s.valve_v(), x::kWsValve);
  for (int i = 0; i < 8; ++i) {
    Eq(t, "drive_state[" + std::to_string(i) + "]", static_cast<int>(s.drive_state()[i]), x::kWsDriveState(i));
    Eq(t, "fault_flags[" + std::to_string(i) + "]", s.fault_flags()[i], x::kWsFault(i));
  }
}
void Check(const hil::MissionCommand& s) {
  const char* t = "MissionCommand";
  EqStamp(t, s);
  Eq(t, "command_id", s.command_id(), x::kCmdId);
  EqStr(t, "issuer", s.issuer().c_str(), x::kCmdIssuer);
  Eq(t, "kind", static_cast<int>(s.kind()), x::kCmdKind);
  Eq(t, "target_depth_m", s.target_depth_m(), x::kCmdTarget);
  Eq(t, "speed_m_per_min", s.speed_m_per_min(), x::kCmdSpeed);
}
void Check(const hil::MissionAck& s) {
  const char* t = "MissionAck";
  EqStamp(t, s);
  Eq(t, "command_id", s.command_id(), x::kAckId);
  EqStr(t, "issuer", s.issuer().c_str(), x::kAckIssuer);
  Eq(t, "accepted", s.accepted(), x::kAckAccepted);
  EqStr(t, "reason", s.reason().c_str(), x::kAckReason);
}
void Check(const hil::MissionStatus& s) {
  const char* t = "MissionStatus";
  EqStamp(t, s);
  Eq(t, "state", static_cast<int>(s.state()), x::kMsState);
  Eq(t, "depth_m", s.depth_m(), x::kMsDepth);
  Eq(t, "planned_depth_m", s.planned_depth_m(), x::kMsPlanned);
  Eq(t, "target_depth_m", s.target_depth_m(), x::kMsTarget);
  Eq(t, "speed_m_per_min", s.speed_m_per_min(), x::kMsSpeed);
  Eq(t, "active_command_id", s.active_command_id(), x::kMsActive);
}
void Check(const hil::Alarm& s) {
  const char* t = "Alarm";
  EqStamp(t, s);
  Eq(t, "severity", static_cast<int>(s.severity()), x::kAlSeverity);
  EqStr(t, "source", s.source().c_str(), x::kAlSource);
  Eq(t, "code", s.code(), x::kAlCode);
  EqStr(t, "text", s.text().c_str(), x::kAlText);
}
void Check(const hil::NodeHealth& s) {
  const char* t = "NodeHealth";
  EqStamp(t, s);
  EqStr(t, "node_name", s.node_name().c_str(), x::kNhName);
  Eq(t, "role", static_cast<int>(s.role()), x::kNhRole);
  Eq(t, "state", static_cast<int>(s.state()), x::kNhState);
  Eq(t, "loop_period_ns", s.loop_period_ns(), x::kNhPeriod);
  Eq(t, "jitter_min_ns", s.jitter_min_ns(), x::kNhJMin);
  Eq(t, "jitter_mean_ns", s.jitter_mean_ns(), x::kNhJMean);
  Eq(t, "jitter_p99_ns", s.jitter_p99_ns(), x::kNhJP99);
  Eq(t, "jitter_max_ns", s.jitter_max_ns(), x::kNhJMax);
  Eq(t, "overruns", s.overruns(), x::kNhOverruns);
  Eq(t, "messages_sent", s.messages_sent(), x::kNhSent);
  Eq(t, "messages_received", s.messages_received(), x::kNhReceived);
  Eq(t, "rejected_samples", s.rejected_samples(), x::kNhRejected);
  Eq(t, "deadline_misses", s.deadline_misses(), x::kNhDeadline);
  Eq(t, "errors", s.errors(), x::kNhErrors);
}
void Check(const hil::CanBusLoad& s) {
  const char* t = "CanBusLoad";
  EqStamp(t, s);
  EqStr(t, "node_name", s.node_name().c_str(), x::kClName);
  EqStr(t, "bus", s.bus().c_str(), x::kClBus);
  Eq(t, "window_ns", s.window_ns(), x::kClWindow);
  Eq(t, "frames", s.frames(), x::kClFrames);
  Eq(t, "bits", s.bits(), x::kClBits);
  Eq(t, "bitrate_bps", s.bitrate_bps(), x::kClBitrate);
  Eq(t, "load_pct", s.load_pct(), x::kClLoad);
  Eq(t, "errors", s.errors(), x::kClErrors);
}

// Loopback only: UDPv4 on 127.0.0.1, unicast discovery towards Cyclone's participant ports
// (RTPS port mapping: 7400 + 250 * domain + 10 + 2 * participant index).
DomainParticipant* MakeParticipant(int domain) {
  DomainParticipantQos pq;
  pq.name("hil_fastdds_peer");
  pq.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.push_back("127.0.0.1");
  pq.transport().user_transports.push_back(udp);
  for (int index = 0; index < 10; ++index) {
    eprosima::fastrtps::rtps::Locator_t peer;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, 127, 0, 0, 1);
    peer.port = static_cast<uint32_t>(7400 + 250 * domain + 10 + 2 * index);
    pq.wire_protocol().builtin.initialPeersList.push_back(peer);
  }
  return DomainParticipantFactory::get_instance()->create_participant(domain, pq);
}

struct Sub {
  virtual ~Sub() = default;
  virtual bool Poll() = 0;  // true once the first sample was taken and checked
  virtual void Wait() = 0;  // until a sample may be there, at most 20 ms
  const char* name = "";
  bool done = false;
};

template <typename T, typename PubSub>
struct TypedSub : Sub {
  TypedSub(DomainParticipant* p, Subscriber* s, const char* topic_name) {
    name = topic_name;
    TypeSupport ts(new PubSub());
    ts.register_type(p);
    topic = p->create_topic(topic_name, ts.get_type_name(), TOPIC_QOS_DEFAULT);
    DataReaderQos rq = DATAREADER_QOS_DEFAULT;
    rq.reliability().kind = BEST_EFFORT_RELIABILITY_QOS;
    rq.durability().kind = VOLATILE_DURABILITY_QOS;
    reader = topic ? s->create_datareader(topic, rq) : nullptr;
    if (!reader) {
      std::fprintf(stderr, "cannot create the Fast DDS reader of %s\n", topic_name);
      std::exit(3);
    }
  }
  bool Poll() override {
    if (done) return true;
    T sample;
    SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      Check(sample);
      std::printf("received %s\n", name);
      done = true;
      return true;
    }
    return false;
  }
  void Wait() override { reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 20000000)); }
  Topic* topic = nullptr;
  DataReader* reader = nullptr;
};

int ReceiveAll(DomainParticipant* p, double timeout_s) {
  Subscriber* s = p->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  if (!s) return 3;
  std::vector<std::unique_ptr<Sub>> subs;
  subs.emplace_back(new TypedSub<hil::SensorReadings, hil::SensorReadingsPubSubType>(p, s, "hil/sensor_readings"));
  subs.emplace_back(new TypedSub<hil::GroundTruth, hil::GroundTruthPubSubType>(p, s, "hil/ground_truth"));
  subs.emplace_back(new TypedSub<hil::WinchSpeedInstructions, hil::WinchSpeedInstructionsPubSubType>(
      p, s, "hil/winch_speed_instructions"));
  subs.emplace_back(new TypedSub<hil::WinchStates, hil::WinchStatesPubSubType>(p, s, "hil/winch_states"));
  subs.emplace_back(new TypedSub<hil::MissionCommand, hil::MissionCommandPubSubType>(p, s, "hil/mission_command"));
  subs.emplace_back(new TypedSub<hil::MissionAck, hil::MissionAckPubSubType>(p, s, "hil/mission_ack"));
  subs.emplace_back(new TypedSub<hil::MissionStatus, hil::MissionStatusPubSubType>(p, s, "hil/mission_status"));
  subs.emplace_back(new TypedSub<hil::Alarm, hil::AlarmPubSubType>(p, s, "hil/alarm"));
  subs.emplace_back(new TypedSub<hil::NodeHealth, hil::NodeHealthPubSubType>(p, s, "hil/node_health"));
  subs.emplace_back(new TypedSub<hil::CanBusLoad, hil::CanBusLoadPubSubType>(p, s, "hil/can_bus_load"));
  std::printf("ready\n");
  std::fflush(stdout);
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  std::size_t got = 0;
  while (got < subs.size() && Clock::now() < deadline) {
    got = 0;
    for (auto& sub : subs) got += sub->Poll() ? 1 : 0;
    if (got < subs.size())  // a bounded wait on the first topic still missing
      for (auto& sub : subs)
        if (!sub->done) {
          sub->Wait();
          break;
        }
  }
  for (auto& sub : subs)
    if (!sub->done) std::fprintf(stderr, "TIMEOUT: nothing received on %s\n", sub->name);
  std::fflush(stdout);
  if (g_mismatches > 0) return 1;
  return got == subs.size() ? 0 : 2;
}

int SendCommand(DomainParticipant* p, double timeout_s) {
  TypeSupport cmd_type(new hil::MissionCommandPubSubType());
  TypeSupport ack_type(new hil::MissionAckPubSubType());
  cmd_type.register_type(p);
  ack_type.register_type(p);
  Topic* cmd_topic = p->create_topic("hil/mission_command", cmd_type.get_type_name(), TOPIC_QOS_DEFAULT);
  Topic* ack_topic = p->create_topic("hil/mission_ack", ack_type.get_type_name(), TOPIC_QOS_DEFAULT);
  Publisher* pub = p->create_publisher(PUBLISHER_QOS_DEFAULT);
  Subscriber* sub = p->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  if (!cmd_topic || !ack_topic || !pub || !sub) return 3;
  DataWriterQos wq = DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = RELIABLE_RELIABILITY_QOS;
  wq.history().kind = KEEP_LAST_HISTORY_QOS;
  wq.history().depth = 32;
  DataWriter* writer = pub->create_datawriter(cmd_topic, wq);
  DataReaderQos rq = DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = BEST_EFFORT_RELIABILITY_QOS;
  DataReader* reader = sub->create_datareader(ack_topic, rq);
  if (!writer || !reader) return 3;

  hil::MissionCommand c;
  c.seq(x::kSeq);
  c.sample_time_ns(x::kSampleTimeNs);
  c.publish_time_ns(x::kPublishTimeNs);
  c.command_id(x::kPeerCmdId);
  c.issuer(x::kPeerCmdIssuer);
  c.kind(static_cast<hil::CommandKind>(x::kPeerCmdKind));
  c.target_depth_m(x::kPeerCmdTarget);
  c.speed_m_per_min(x::kPeerCmdSpeed);

  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < deadline) {
    writer->write(&c);
    // Bounded wait for the ack (this is the peer's pacing: 50 ms per command).
    if (reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 50000000))) {
      hil::MissionAck a;
      SampleInfo info;
      while (reader->take_next_sample(&a, &info) == ReturnCode_t::RETCODE_OK)
        if (info.valid_data && a.command_id() == x::kPeerCmdId) {
          std::printf("ack received: accepted=%d reason='%s'\n", a.accepted() ? 1 : 0, a.reason().c_str());
          return a.accepted() ? 0 : 1;
        }
    }
  }
  std::fprintf(stderr, "TIMEOUT: no MissionAck for command %llu\n", static_cast<unsigned long long>(x::kPeerCmdId));
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s receive-all|send-command DOMAIN TIMEOUT_S\n", argv[0]);
    return 3;
  }
  const std::string mode = argv[1];
  const int domain = std::atoi(argv[2]);
  const double timeout_s = std::atof(argv[3]);
  if (domain < 0 || domain > 232 || !(timeout_s > 0) || (mode != "receive-all" && mode != "send-command")) {
    std::fprintf(stderr, "bad arguments\n");
    return 3;
  }
  DomainParticipant* p = MakeParticipant(domain);
  if (!p) {
    std::fprintf(stderr, "cannot create the Fast DDS participant\n");
    return 3;
  }
  const int rc = mode == "receive-all" ? ReceiveAll(p, timeout_s) : SendCommand(p, timeout_s);
  p->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(p);
  return rc;
}
