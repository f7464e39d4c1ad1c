// Maps each generated C type of idl/hil.idl to its descriptor, topic name and QoS kind.
// Topic names are "hil/<type in snake case>" (docs/icd.md (part 1, DDS)).
#pragma once

#include "hil.h"
#include "interfaces/dds/qos.hpp"

namespace hil::dds {

template <typename T>
struct TopicTraits;  // undefined for a type that is not a topic

#define HIL_DDS_TOPIC(Type, Name, Kind)                                        \
  template <>                                                                  \
  struct TopicTraits<Type> {                                                   \
    static const dds_topic_descriptor_t* descriptor() { return &Type##_desc; } \
    static constexpr const char* kName = Name;                                 \
    static constexpr TopicKind kKind = Kind;                                   \
  };

HIL_DDS_TOPIC(hil_SensorReadings, "hil/sensor_readings", TopicKind::kStream)
HIL_DDS_TOPIC(hil_GroundTruth, "hil/ground_truth", TopicKind::kStream)
HIL_DDS_TOPIC(hil_WinchSpeedInstructions, "hil/winch_speed_instructions", TopicKind::kInstruction)
HIL_DDS_TOPIC(hil_WinchStates, "hil/winch_states", TopicKind::kStream)
HIL_DDS_TOPIC(hil_MissionCommand, "hil/mission_command", TopicKind::kCommand)
HIL_DDS_TOPIC(hil_MissionAck, "hil/mission_ack", TopicKind::kCommand)
HIL_DDS_TOPIC(hil_MissionStatus, "hil/mission_status", TopicKind::kStatus)
HIL_DDS_TOPIC(hil_Alarm, "hil/alarm", TopicKind::kEvent)
HIL_DDS_TOPIC(hil_FaultEvent, "hil/fault_event", TopicKind::kEvent)
HIL_DDS_TOPIC(hil_NodeHealth, "hil/node_health", TopicKind::kStatus)
HIL_DDS_TOPIC(hil_CanBusLoad, "hil/can_bus_load", TopicKind::kStatus)
HIL_DDS_TOPIC(hil_LockstepTick, "hil/lockstep_tick", TopicKind::kLockstep)
HIL_DDS_TOPIC(hil_LockstepDone, "hil/lockstep_done", TopicKind::kLockstep)
HIL_DDS_TOPIC(hil_Verdict, "hil/verdict", TopicKind::kStatus)

#undef HIL_DDS_TOPIC

template <typename T>
concept HilTopic = requires {
  TopicTraits<T>::kName;
};

}  // namespace hil::dds
