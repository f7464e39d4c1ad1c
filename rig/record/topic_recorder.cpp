#include "rig/record/topic_recorder.hpp"

#include "hil_idl_text.hpp"

namespace hil::record {
namespace {
template <typename T>
Status AddTopic(McapWriter& w, const char* type_name, std::uint16_t& channel) {
  const std::string topic = dds::TopicTraits<T>::kName;
  const std::uint16_t schema = w.AddSchema(type_name, "omgidl", kHilIdlText);
  if (schema == 0) return Status::Error("cannot write the schema of " + topic);
  channel = w.AddChannel(schema, topic, "cdr");
  if (channel == 0) return Status::Error("cannot write the channel of " + topic);
  return {};
}
}  // namespace

const char* TopicRecorder::TopicName(RecordedTopic t) {
  switch (t) {
    case RecordedTopic::kSensorReadings:
      return dds::TopicTraits<hil_SensorReadings>::kName;
    case RecordedTopic::kGroundTruth:
      return dds::TopicTraits<hil_GroundTruth>::kName;
    case RecordedTopic::kWinchSpeedInstructions:
      return dds::TopicTraits<hil_WinchSpeedInstructions>::kName;
    case RecordedTopic::kWinchStates:
      return dds::TopicTraits<hil_WinchStates>::kName;
    case RecordedTopic::kMissionCommand:
      return dds::TopicTraits<hil_MissionCommand>::kName;
    case RecordedTopic::kMissionAck:
      return dds::TopicTraits<hil_MissionAck>::kName;
    case RecordedTopic::kMissionStatus:
      return dds::TopicTraits<hil_MissionStatus>::kName;
    case RecordedTopic::kAlarm:
      return dds::TopicTraits<hil_Alarm>::kName;
    case RecordedTopic::kNodeHealth:
      return dds::TopicTraits<hil_NodeHealth>::kName;
    case RecordedTopic::kVerdict:
      return dds::TopicTraits<hil_Verdict>::kName;
    case RecordedTopic::kCanBusLoad:
      return dds::TopicTraits<hil_CanBusLoad>::kName;
    case RecordedTopic::kFaultEvent:
      return dds::TopicTraits<hil_FaultEvent>::kName;
    case RecordedTopic::kCount:
      break;
  }
  return "?";
}

const char* TopicRecorder::TypeName(RecordedTopic t) {
  switch (t) {
    case RecordedTopic::kSensorReadings:
      return "hil::SensorReadings";
    case RecordedTopic::kGroundTruth:
      return "hil::GroundTruth";
    case RecordedTopic::kWinchSpeedInstructions:
      return "hil::WinchSpeedInstructions";
    case RecordedTopic::kWinchStates:
      return "hil::WinchStates";
    case RecordedTopic::kMissionCommand:
      return "hil::MissionCommand";
    case RecordedTopic::kMissionAck:
      return "hil::MissionAck";
    case RecordedTopic::kMissionStatus:
      return "hil::MissionStatus";
    case RecordedTopic::kAlarm:
      return "hil::Alarm";
    case RecordedTopic::kNodeHealth:
      return "hil::NodeHealth";
    case RecordedTopic::kVerdict:
      return "hil::Verdict";
    case RecordedTopic::kCanBusLoad:
      return "hil::CanBusLoad";
    case RecordedTopic::kFaultEvent:
      return "hil::FaultEvent";
    case RecordedTopic::kCount:
      break;
  }
  return "?";
}

Status TopicRecorder::Open(const std::string& path) {
  received_ = {};
  if (Status s = writer_.Open(path); !s) return s;
  auto& c = channel_;
  using R = RecordedTopic;
  auto at = [&c](R t) -> std::uint16_t& { return c[static_cast<std::size_t>(t)]; };
  auto add = [&]<typename T>(R t) { return AddTopic<T>(writer_, TypeName(t), at(t)); };
  for (Status s :
       {add.operator()<hil_SensorReadings>(R::kSensorReadings), add.operator()<hil_GroundTruth>(R::kGroundTruth),
        add.operator()<hil_WinchSpeedInstructions>(R::kWinchSpeedInstructions),
        add.operator()<hil_WinchStates>(R::kWinchStates), add.operator()<hil_MissionCommand>(R::kMissionCommand),
        add.operator()<hil_MissionAck>(R::kMissionAck), add.operator()<hil_MissionStatus>(R::kMissionStatus),
        add.operator()<hil_Alarm>(R::kAlarm), add.operator()<hil_NodeHealth>(R::kNodeHealth),
        add.operator()<hil_Verdict>(R::kVerdict), add.operator()<hil_CanBusLoad>(R::kCanBusLoad),
        add.operator()<hil_FaultEvent>(R::kFaultEvent)})
    if (!s) return Status::Error(path + ": " + s.message());
  return writer_.Flush();
}

std::map<std::string, std::uint64_t> TopicRecorder::Counts() const {
  std::map<std::string, std::uint64_t> m;
  for (std::size_t i = 0; i < kTopics; ++i) m[TopicName(static_cast<RecordedTopic>(i))] = received_[i];
  return m;
}

}  // namespace hil::record
