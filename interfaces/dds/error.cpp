#include "interfaces/dds/error.hpp"

namespace hil::dds {
namespace {
std::string Message(const char* call, dds_return_t rc, const std::string& detail) {
  std::string m = std::string(call) + " failed: " + dds_strretcode(rc) + " (" + std::to_string(rc) + ")";
  if (!detail.empty()) m += ": " + detail;
  return m;
}
}  // namespace

DdsError::DdsError(const char* call, dds_return_t rc, const std::string& detail)
    : std::runtime_error(Message(call, rc, detail)), call_(call), rc_(rc) {}

}  // namespace hil::dds
