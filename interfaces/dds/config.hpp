// Which DDS domain a node joins and with which Cyclone configuration.
#pragma once

#include <string>
#include <string_view>

namespace hil::dds {

/// domain_id: 0..232 (233 and above overflow the RTPS port range).
/// profile: "loopback" (built in: lo only, unicast 127.0.0.1), "multihost" (built in: LAN,
/// multicast discovery) or the path of a Cyclone XML file (anything containing '/' or ending
/// in ".xml").
/// security_dir: a PKI directory (`hil-rig pki init`, docs/operating.md "DDS Security"); when set,
/// the profile gets the <Security> section of identity `identity` of it (security.hpp).
struct DdsConfig {
  int domain_id = 0;
  std::string profile = "loopback";
  std::string security_dir;
  std::string identity;
};

inline constexpr int kMaxDomainId = 232;

/// Parses the two keys of a node's configuration (`dds.domain_id`, `dds.profile`). Throws
/// std::invalid_argument naming the key, the value and what was expected.
DdsConfig ParseDdsConfig(std::string_view domain_id, std::string_view profile);

/// Checks a DdsConfig built in code; same errors as ParseDdsConfig.
void ValidateDdsConfig(const DdsConfig& c);

/// The Cyclone XML text of the profile (reads the file for a path), with its <Security> section
/// when security_dir is set. Throws std::invalid_argument if the file cannot be read.
std::string ProfileXml(const DdsConfig& c);

/// The built-in profiles' XML (as installed in interfaces/dds/config/).
std::string_view BuiltinProfileXml(std::string_view name);  // empty if not built in

}  // namespace hil::dds
