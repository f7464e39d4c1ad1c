#include "interfaces/dds/config.hpp"

#include "interfaces/dds/security.hpp"

#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hil::dds {
namespace {

bool IsPath(std::string_view p) {
  return p.find('/') != std::string_view::npos || (p.size() > 4 && p.substr(p.size() - 4) == ".xml");
}

[[noreturn]] void Bad(std::string_view key, std::string_view value, std::string_view expected) {
  throw std::invalid_argument(std::string(key) + ": '" + std::string(value) + "' is not valid: expected " +
                              std::string(expected));
}

constexpr std::string_view kProfileExpected = "\"loopback\", \"multihost\" or the path of a Cyclone XML file";

void CheckProfile(std::string_view profile) {
  if (profile == "loopback" || profile == "multihost") return;
  if (profile.empty() || !IsPath(profile)) Bad("dds.profile", profile, kProfileExpected);
}

}  // namespace

DdsConfig ParseDdsConfig(std::string_view domain_id, std::string_view profile) {
  DdsConfig c;
  int v = -1;
  const char* end = domain_id.data() + domain_id.size();
  auto [p, ec] = std::from_chars(domain_id.data(), end, v);
  if (domain_id.empty() || ec != std::errc() || p != end || v < 0 || v > kMaxDomainId)
    Bad("dds.domain_id", domain_id, "an integer 0..232");
  c.domain_id = v;
  CheckProfile(profile);
  c.profile = std::string(profile);
  return c;
}

void ValidateDdsConfig(const DdsConfig& c) {
  if (c.domain_id < 0 || c.domain_id > kMaxDomainId)
    Bad("dds.domain_id", std::to_string(c.domain_id), "an integer 0..232");
  CheckProfile(c.profile);
}

namespace {
std::string BaseProfileXml(const DdsConfig& c) {
  if (auto builtin = BuiltinProfileXml(c.profile); !builtin.empty()) return std::string(builtin);
  std::ifstream in(c.profile);
  if (!in) Bad("dds.profile", c.profile, "a readable Cyclone XML file (cannot open it)");
  std::ostringstream s;
  s << in.rdbuf();
  std::string xml = s.str();
  if (xml.find("<CycloneDDS") == std::string::npos)
    Bad("dds.profile", c.profile, "a Cyclone XML file (no <CycloneDDS> element in it)");
  return xml;
}
}  // namespace

std::string ProfileXml(const DdsConfig& c) {
  ValidateDdsConfig(c);
  std::string xml = BaseProfileXml(c);
  if (c.security_dir.empty()) return xml;
  if (c.identity.empty()) Bad("dds identity", c.identity, "the name of an identity of the PKI directory");
  return WithSecurity(xml, SecurityElement(FilesOf(c.security_dir, c.identity)));
}

}  // namespace hil::dds
