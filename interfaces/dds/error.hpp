// The one exception of the DDS layer: which dds_* call failed, and Cyclone's text for why.
#pragma once

#include <dds/dds.h>

#include <stdexcept>
#include <string>

namespace hil::dds {

class DdsError : public std::runtime_error {
 public:
  DdsError(const char* call, dds_return_t rc, const std::string& detail = {});
  const char* call() const noexcept { return call_; }
  dds_return_t retcode() const noexcept { return rc_; }

 private:
  const char* call_;
  dds_return_t rc_;
};

/// Throws DdsError when rc < 0 (an entity handle or a return code); returns rc otherwise.
inline dds_return_t Check(dds_return_t rc, const char* call) {
  if (rc < 0) throw DdsError(call, rc);
  return rc;
}

/// Check for a call on one topic: a refusal names the topic, and when DDS Security refused it,
/// says that the participant's permissions document does not allow it.
inline dds_return_t CheckOnTopic(dds_return_t rc, const char* call, const char* topic) {
  if (rc >= 0) return rc;
  if (rc == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY)
    throw DdsError(call, rc,
                   std::string("topic ") + topic + ": the participant's permissions document does not allow it");
  throw DdsError(call, rc, std::string("topic ") + topic);
}

}  // namespace hil::dds
