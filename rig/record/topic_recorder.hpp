// Records DDS samples of the rig's topics into one MCAP file (McapWriter): one channel per
// topic (named as on the wire, e.g. "hil/ground_truth"), JSON messages with a JSON Schema
// derived from the IDL type (interfaces/dds/json.hpp), so that Foxglove Studio and
// @mcap/core open it. Log time is the sample's sample_time_ns (simulated time in lockstep,
// CLOCK_MONOTONIC in real time), publish time its publish_time_ns.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <ostream>
#include <streambuf>
#include <string>

#include "interfaces/dds/json.hpp"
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
  /// A recorder with no file open; `flush_period_ns` of log time bounds what a SIGKILL loses.
  explicit TopicRecorder(std::int64_t flush_period_ns = kDefaultFlushPeriodNs)
      : writer_(McapWriterOptions{flush_period_ns, false}) {}

  /// Opens `path` and writes a schema and a channel for every RecordedTopic.
  Status Open(const std::string& path);

  /// Records one sample (a no-op when not open). Returns the writer's status.
  template <typename T>
  Status Record(const T& sample) {
    if (!writer_.IsOpen()) return {};
    constexpr RecordedTopic topic = TopicOf<T>();
    ++received_[static_cast<std::size_t>(topic)];
    nlohmann::json& doc = json_[static_cast<std::size_t>(topic)];
    to_json(doc, sample);  // in place: the topic's document from the previous sample
    text_.clear();
    text_out_ << doc;  // into text_, whose capacity stays (the same text as doc.dump())
    return writer_.Write(channel_[static_cast<std::size_t>(topic)], static_cast<std::uint32_t>(sample.seq),
                         sample.sample_time_ns, sample.publish_time_ns, text_);
  }

  /// Writes the summary and footer.
  Status Close() { return writer_.Close(); }
  /// True while a file is open.
  bool IsOpen() const { return writer_.IsOpen(); }
  /// Samples recorded per topic name, for comparison with the file's statistics.
  std::map<std::string, std::uint64_t> Counts() const;
  /// The wire name of a topic.
  static const char* TopicName(RecordedTopic t);

 private:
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

  static constexpr std::size_t kTopics = static_cast<std::size_t>(RecordedTopic::kCount);
  McapWriter writer_;
  std::array<std::uint16_t, kTopics> channel_{};
  std::array<std::uint64_t, kTopics> received_{};
  /// Appends what an ostream writes to a string the owner clears and reuses.
  class AppendToString : public std::streambuf {
   public:
    explicit AppendToString(std::string& s) : s_(s) {}

   protected:
    int_type overflow(int_type c) override {
      if (!traits_type::eq_int_type(c, traits_type::eof())) s_.push_back(traits_type::to_char_type(c));
      return traits_type::not_eof(c);
    }
    std::streamsize xsputn(const char* p, std::streamsize n) override {
      s_.append(p, static_cast<std::size_t>(n));
      return n;
    }

   private:
    std::string& s_;
  };
  std::array<nlohmann::json, kTopics> json_{};  ///< per topic: the last sample's document, refreshed in place
  std::string text_;                            ///< the message text, reused
  AppendToString text_buf_{text_};
  std::ostream text_out_{&text_buf_};
};

}  // namespace hil::record
