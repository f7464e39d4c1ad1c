#include "interfaces/dds/policy_thread.hpp"

#include <pthread.h>
#include <sched.h>

#include <cstring>

namespace hil::dds {

std::string PolicyThread::NameAndPolicy(const char* name, int fifo_priority) noexcept {
  pthread_setname_np(pthread_self(), name);
  sched_param sp{};
  sp.sched_priority = fifo_priority > 0 ? fifo_priority : 0;
  const int rc = pthread_setschedparam(pthread_self(), fifo_priority > 0 ? SCHED_FIFO : SCHED_OTHER, &sp);
  return rc == 0 ? std::string() : std::string(std::strerror(rc));
}

}  // namespace hil::dds
