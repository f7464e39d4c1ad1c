#include "rig/faultbox/dds_bridge.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <span>

#include "interfaces/dds/dds.hpp"

namespace hil::faultbox {
namespace {

using std::chrono::milliseconds;

/// The reader QoS of a topic's consumers: a stream is reliable in lockstep (every step's sample
/// counts), best effort in real time (the newest counts).
template <typename T>
dds::Qos ReaderQos(bool lockstep) {
  constexpr dds::TopicKind k = dds::TopicTraits<T>::kKind;
  if (k == dds::TopicKind::kStream) return dds::Qos(lockstep ? dds::TopicKind::kStreamReliable : k);
  return dds::Qos(k);
}

/// One topic from one domain to the other: what the reader takes (priming samples and samples
/// that would fail validation included: a wire passes what it gets) the writer writes as it is.
/// A priming sample is forwarded when it has come: the bridge's own session with the plant's
/// writer works from then on, so a reader that gets it from the bridge gets what follows.
template <typename T>
struct Relay {
  Relay(const dds::Participant& from, const dds::Participant& to, bool lockstep)
      : topic_from(from),
        topic_to(to),
        reader(from, topic_from, ReaderQos<T>(lockstep), {false}),
        writer(to, topic_to) {}

  /// Takes what is there into `buf`; returns how many.
  std::size_t Take() { return reader.TakeUnjudged(std::span<T>(buf)); }

  dds::Topic<T> topic_from, topic_to;
  dds::Reader<T> reader;
  dds::Writer<T> writer;
  std::array<T, dds::kMaxBatch> buf{};
};

enum Token : dds_attach_t { kTick = 1, kSensors, kTruth, kFault, kHealth, kAlarm, kLoad, kDone };

}  // namespace

struct DdsBridge::Sides {
  Sides(const dds::DdsConfig& cabinet_cfg, const dds::DdsConfig& plant_cfg, bool lockstep)
      : plant(plant_cfg),
        cabinet(cabinet_cfg),
        ws_plant(plant),
        ws_cabinet(cabinet),
        tick(plant, cabinet, lockstep),
        sensors(plant, cabinet, lockstep),
        truth(plant, cabinet, lockstep),
        fault(plant, cabinet, lockstep),
        health(plant, cabinet, lockstep),
        alarm(plant, cabinet, lockstep),
        load(plant, cabinet, lockstep),
        done(cabinet, plant, lockstep) {
    ws_plant.Attach(tick.reader, kTick);
    ws_plant.Attach(sensors.reader, kSensors);
    ws_plant.Attach(truth.reader, kTruth);
    ws_plant.Attach(fault.reader, kFault);
    ws_plant.Attach(health.reader, kHealth);
    ws_plant.Attach(alarm.reader, kAlarm);
    ws_plant.Attach(load.reader, kLoad);
    ws_cabinet.Attach(done.reader, kDone);
  }
  dds::Participant plant, cabinet;
  dds::WaitSet ws_plant, ws_cabinet;
  Relay<hil_LockstepTick> tick;
  Relay<hil_SensorReadings> sensors;
  Relay<hil_GroundTruth> truth;
  Relay<hil_FaultEvent> fault;
  Relay<hil_NodeHealth> health;
  Relay<hil_Alarm> alarm;
  Relay<hil_CanBusLoad> load;
  Relay<hil_LockstepDone> done;
  SampleOut out;
};

DdsBridge::DdsBridge(const dds::DdsConfig& cabinet, const dds::DdsConfig& plant,
                     const std::vector<config::FaultSpec>& plan, std::uint64_t seed, bool lockstep,
                     std::int64_t sample_period_ns, time::Clock& mono, TickTime on_tick)
    : sides_(std::make_unique<Sides>(cabinet, plant, lockstep)),
      stage_(plan, seed, lockstep, sample_period_ns),
      lockstep_(lockstep),
      mono_(mono),
      plan_(plan),
      on_tick_(std::move(on_tick)) {
  spdlog::info("bridging DDS from the plant's domain {} to the cabinet's domain {}, {}: {} DDS fault(s) of the plan",
               plant.domain_id, cabinet.domain_id, lockstep ? "lockstep" : "real time",
               stage_.HasFaults() ? std::count_if(plan.begin(), plan.end(),
                                                  [](const config::FaultSpec& f) { return config::IsDdsFault(f.kind); })
                                  : 0);
  from_plant_ = std::jthread([this](std::stop_token s) { FromPlant(s); });
  to_plant_ = std::jthread([this](std::stop_token s) { ToPlant(s); });
}

DdsBridge::~DdsBridge() {
  from_plant_.request_stop();
  to_plant_.request_stop();
  sides_->ws_plant.Wake();
  sides_->ws_cabinet.Wake();
  from_plant_.join();
  to_plant_.join();
}

BridgeCounters DdsBridge::counters() const { return {in_.load(), forwarded_.load(), ticks_without_.load()}; }

DdsStageCounters DdsBridge::stage_counters() const {
  DdsStageCounters c;
  c.lost = lost_.load();
  c.delayed = delayed_.load();
  c.replayed = replayed_.load();
  c.altered = altered_.load();
  c.overflow = overflow_.load();
  return c;
}

void DdsBridge::FromPlant(std::stop_token stop) {
  Sides& s = *sides_;
  const auto pass = [this](auto& relay) {
    const std::size_t n = relay.Take();
    in_ += n;
    for (std::size_t i = 0; i < n; ++i) relay.writer.Write(relay.buf[i]);
    forwarded_ += n;
  };
  while (!stop.stop_requested()) {
    // Delayed samples are released on time: wake every millisecond while one waits.
    const milliseconds wait = stage_.Pending() ? milliseconds(1) : milliseconds(50);
    s.ws_plant.Wait(wait);
    // Fault events first: in real time they switch the DDS faults (the plan's time as the plant
    // has it).
    {
      const std::size_t n = s.fault.Take();
      in_ += n;
      for (std::size_t i = 0; i < n; ++i) {
        const hil_FaultEvent& e = s.fault.buf[i];
        if (e.seq != 0 && !lockstep_ && e.fault_index < plan_.size() && config::IsDdsFault(plan_[e.fault_index].kind)) {
          stage_.SetActive(e.fault_index, e.active);
          spdlog::info("{} of {} {} at plan time {:.3f} s", e.kind, e.target, e.active ? "begins" : "ends",
                       static_cast<double>(e.sample_time_ns) * 1e-9);
        }
        s.fault.writer.Write(e);
      }
      forwarded_ += n;
    }
    // Sensor readings before the tick of their step, so that a step's reading is there when the
    // master acts on its tick.
    {
      const std::size_t n = s.sensors.Take();
      in_ += n;
      const std::int64_t now = mono_.Now().count();
      for (std::size_t i = 0; i < n; ++i) {
        s.out.Clear();
        stage_.OnSample(s.sensors.buf[i], now, s.out);
        for (const hil_SensorReadings& r : s.out) s.sensors.writer.Write(r);
        forwarded_ += s.out.size();
      }
      if (stage_.Pending()) {
        s.out.Clear();
        stage_.Tick(now, s.out);
        for (const hil_SensorReadings& r : s.out) s.sensors.writer.Write(r);
        forwarded_ += s.out.size();
      }
    }
    {
      const std::size_t n = s.tick.Take();
      in_ += n;
      for (std::size_t i = 0; i < n; ++i) {
        hil_LockstepTick t = s.tick.buf[i];
        if (t.seq != 0 && t.sensors_published && stage_.Loses(t.sample_time_ns)) {
          t.sensors_published = false;  // its sample is lost on the way: the master goes on without
          ++ticks_without_;
        }
        s.tick.writer.Write(t);
        if (t.seq != 0 && on_tick_) on_tick_(t.sample_time_ns);
      }
      forwarded_ += n;
    }
    pass(s.truth);
    pass(s.health);
    pass(s.alarm);
    pass(s.load);
    const DdsStageCounters& k = stage_.counters();
    lost_ = k.lost;
    delayed_ = k.delayed;
    replayed_ = k.replayed;
    altered_ = k.altered;
    overflow_ = k.overflow;
  }
}

void DdsBridge::ToPlant(std::stop_token stop) {
  Sides& s = *sides_;
  while (!stop.stop_requested()) {
    s.ws_cabinet.Wait(milliseconds(50));
    const std::size_t n = s.done.Take();
    in_ += n;
    for (std::size_t i = 0; i < n; ++i) s.done.writer.Write(s.done.buf[i]);
    forwarded_ += n;
  }
}

}  // namespace hil::faultbox
