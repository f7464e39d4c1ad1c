#include "rig/record/topic_recorder.hpp"

namespace hil::record {
namespace {
template <typename T>
Status AddTopic(McapWriter& w, const char* type_name, std::uint16_t& channel) {
  const std::string topic = dds::TopicTraits<T>::kName;
  const std::uint16_t schema = w.AddSchema(type_name, "jsonschema", dds::SchemaOf<T>(type_name).dump());
  if (schema == 0) return Status::Error("cannot write the schema of " + topic);
  channel = w.AddChannel(schema, topic, "json");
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

Status TopicRecorder::Open(const std::string& path) {
  received_ = {};
  if (Status s = writer_.Open(path); !s) return s;
  auto& c = channel_;
  using R = RecordedTopic;
  auto at = [&c](R t) -> std::uint16_t& { return c[static_cast<std::size_t>(t)]; };
  for (Status s :
       {AddTopic<hil_SensorReadings>(writer_, "hil::SensorReadings", at(R::kSensorReadings)),
        AddTopic<hil_GroundTruth>(writer_, "hil::GroundTruth", at(R::kGroundTruth)),
        AddTopic<hil_WinchSpeedInstructions>(writer_, "hil::WinchSpeedInstructions", at(R::kWinchSpeedInstructions)),
        AddTopic<hil_WinchStates>(writer_, "hil::WinchStates", at(R::kWinchStates)),
        AddTopic<hil_MissionCommand>(writer_, "hil::MissionCommand", at(R::kMissionCommand)),
        AddTopic<hil_MissionAck>(writer_, "hil::MissionAck", at(R::kMissionAck)),
        AddTopic<hil_MissionStatus>(writer_, "hil::MissionStatus", at(R::kMissionStatus)),
        AddTopic<hil_Alarm>(writer_, "hil::Alarm", at(R::kAlarm)),
        AddTopic<hil_NodeHealth>(writer_, "hil::NodeHealth", at(R::kNodeHealth)),
        AddTopic<hil_Verdict>(writer_, "hil::Verdict", at(R::kVerdict)),
        AddTopic<hil_CanBusLoad>(writer_, "hil::CanBusLoad", at(R::kCanBusLoad)),
        AddTopic<hil_FaultEvent>(writer_, "hil::FaultEvent", at(R::kFaultEvent))})
    if (!s) return Status::Error(path + ": " + s.message());
  return writer_.Flush();
}

std::map<std::string, std::uint64_t> TopicRecorder::Counts() const {
  std::map<std::string, std::uint64_t> m;
  for (std::size_t i = 0; i < kTopics; ++i) m[TopicName(static_cast<RecordedTopic>(i))] = received_[i];
  return m;
}

}  // namespace hil::record
