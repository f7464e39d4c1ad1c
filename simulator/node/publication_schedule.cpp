#include "simulator/node/publication_schedule.hpp"

#include <algorithm>
#include <cmath>

namespace hil::sim {

std::int64_t StepsPerPeriod(double period_s, std::chrono::nanoseconds step) {
  return std::max<std::int64_t>(1, std::llround(period_s * 1e9 / static_cast<double>(step.count())));
}

PublicationSchedule::PublicationSchedule(double sensor_period_s, double truth_period_s, std::chrono::nanoseconds step)
    : sensors_(StepsPerPeriod(sensor_period_s, step)), truth_(StepsPerPeriod(truth_period_s, step)) {}

}  // namespace hil::sim
