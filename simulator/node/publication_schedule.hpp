// Which of the simulator's periodic publications fall due at step k of its loop: a period of
// the loop's step (the plant step in real time, the SYNC period in lockstep) is a whole number
// of steps, rounded, at least one, counted from step 0. Pure: no clock, no I/O.
#pragma once

#include <chrono>
#include <cstdint>

namespace hil::sim {

/// Steps of `step` in `period_s` seconds, rounded, at least 1.
std::int64_t StepsPerPeriod(double period_s, std::chrono::nanoseconds step);

/// The sensor and ground-truth periods in steps of one loop (health: node::HealthCadence).
class PublicationSchedule {
 public:
  /// Periods in seconds; `step` is the loop's step.
  PublicationSchedule(double sensor_period_s, double truth_period_s, std::chrono::nanoseconds step);
  /// hil/sensor_readings is due at step k.
  bool SensorsDue(std::int64_t k) const { return k % sensors_ == 0; }
  /// hil/ground_truth is due at step k.
  bool TruthDue(std::int64_t k) const { return k % truth_ == 0; }

 private:
  std::int64_t sensors_, truth_;
};

}  // namespace hil::sim
