// Records DDS samples of the rig's topics into one MCAP file (McapWriter): one channel per
// topic (named as on the wire, e.g. "hil/ground_truth"), each message the CDR bytes DDS carries
// (interfaces/dds/cdr.hpp, message encoding "cdr"), each schema idl/hil.idl itself (encoding
// "omgidl", named for its type, e.g. "hil::GroundTruth"), so that Foxglove and any OMG IDL tool
// decode every field and enumerator by name. Log time is the sample's sample_time_ns (simulated
// time in lockstep, CLOCK_MONOTONIC in real time), publish time its publish_time_ns.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <utility>

#include "interfaces/dds/cdr.hpp"
#include "interfaces/dds/topics.hpp"
#include "rig/record/mcap_writer.hpp"

namespace hil::record {

/// The topics a TopicRecorder writes, in channel order.
enum class RecordedTopic : std::uint8_t {
  kSensorReadings,
  kGroundTruth,
  kWinchSpeedInstructions,
  kWinchStates,
  kMissionCommand,
  kMissionAck,
  kMissionStatus,
  kAlarm,
  kNodeHealth,
  kVerdict,
  kCanBusLoad,
  kFaultEvent,
  kCount
};

/// One MCAP file of DDS samples. Not thread-safe; the caller takes the samples.
class TopicRecorder {
 public:
  /// A recorder with no file open, writing with `options` (flush_period_ns of log time bounds
  /// what a SIGKILL loses: the open chunk).
  explicit TopicRecorder(McapWriterOptions options = {}) : writer_(std::move(options)) {}

  /// Opens `path` and writes a schema and a channel for every RecordedTopic.
  Status Open(const std::string& path);
  /// Adds a Metadata record (see McapWriter::AddMetadata).
  Status AddMetadata(std::string_view name, const std::map<std::string, std::string>& metadata) {
    return writer_.AddMetadata(name, metadata);
  }
  /// Adds an Attachment record (see McapWriter::AddAttachment).
  Status AddAttachment(std::string_view name, std::string_view media_type, std::string_view data,
                       std::int64_t log_time_ns, std::int64_t create_time_ns) {
    return writer_.AddAttachment(name, media_type, data, log_time_ns, create_time_ns);
  }

  /// Records one sample (a no-op when not open). Returns the writer's status.
  template <typename T>
  Status Record(const T& sample) {
    if (!writer_.IsOpen()) return {};
    constexpr RecordedTopic topic = TopicOf<T>();
    ++received_[static_cast<std::size_t>(topic)];
    return writer_.Write(channel_[static_cast<std::size_t>(topic)], static_cast<std::uint32_t>(sample.seq),
                         sample.sample_time_ns, sample.publish_time_ns, cdr_.Write(sample));
  }

  /// Writes the summary and footer.
  Status Close() { return writer_.Close(); }
  /// True while a file is open.
  bool IsOpen() const { return writer_.IsOpen(); }
  /// Samples recorded per topic name, for comparison with the file's statistics.
  std::map<std::string, std::uint64_t> Counts() const;
  /// The wire name of a topic.
  static const char* TopicName(RecordedTopic t);
  /// The IDL name of a topic's type (its schema's name), e.g. "hil::GroundTruth".
  static const char* TypeName(RecordedTopic t);
  /// The topic of a sample type (a compile error for a type that is not recorded).
  template <typename T>
  static constexpr RecordedTopic TopicOf() {
    if constexpr (std::is_same_v<T, hil_SensorReadings>) return RecordedTopic::kSensorReadings;
    else if constexpr (std::is_same_v<T, hil_GroundTruth>) return RecordedTopic::kGroundTruth;
    else if constexpr (std::is_same_v<T, hil_WinchSpeedInstructions>) return RecordedTopic::kWinchSpeedInstructions;
    else if constexpr (std::is_same_v<T, hil_WinchStates>) return RecordedTopic::kWinchStates;
    else if constexpr (std::is_same_v<T, hil_MissionCommand>) return RecordedTopic::kMissionCommand;
    else if constexpr (std::is_same_v<T, hil_MissionAck>) return RecordedTopic::kMissionAck;
    else if constexpr (std::is_same_v<T, hil_MissionStatus>) return RecordedTopic::kMissionStatus;
    else if constexpr (std::is_same_v<T, hil_Alarm>) return RecordedTopic::kAlarm;
    else if constexpr (std::is_same_v<T, hil_NodeHealth>) return RecordedTopic::kNodeHealth;
    else if constexpr (std::is_same_v<T, hil_CanBusLoad>) return RecordedTopic::kCanBusLoad;
    else if constexpr (std::is_same_v<T, hil_FaultEvent>) return RecordedTopic::kFaultEvent;
    else {
      static_assert(std::is_same_v<T, hil_Verdict>, "not a recorded topic");
      return RecordedTopic::kVerdict;
    }
  }

  /// The writer (for its counters).
  const McapWriter& writer() const noexcept { return writer_; }

 private:
  static constexpr std::size_t kTopics = static_cast<std::size_t>(RecordedTopic::kCount);
  McapWriter writer_;
  std::array<std::uint16_t, kTopics> channel_{};
  std::array<std::uint64_t, kTopics> received_{};
  dds::CdrWriter cdr_;  ///< the sample's CDR, in a reused buffer
};

}  // namespace hil::record
