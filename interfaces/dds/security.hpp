// DDS Security for the rig (docs/operating.md, "DDS Security"): who may publish and read each
// topic, and the Cyclone configuration that turns the OMG DDS Security plugins (authentication
// PKI-DH, access control with signed governance and permissions documents, AES-GCM
// cryptography) on for one identity. A secured node is configured through its Cyclone XML
// profile only: the rig writes each process a profile with its identity's <Security> section, and
// a production binary given such a profile needs no code change.
#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace hil::dds {

/// One identity of a secured rig: the processes that run under it, its certificate's common name,
/// and the topics its permissions document allows it to publish and to read (docs/icd.md's
/// producers and consumers; a topic in neither list is denied).
struct IdentityAccess {
  std::string_view name;         ///< folder of the identity in the PKI directory, e.g. "master"
  std::string_view common_name;  ///< certificate subject CN, e.g. "hil-master"
  std::string_view what;         ///< the processes that use it
  std::vector<std::string_view> publish;
  std::vector<std::string_view> subscribe;
};

/// Every identity of the rig, in a fixed order: simulator, master, speed_controller, monitor,
/// faultbox, rig, replay.
const std::vector<IdentityAccess>& RigIdentities();

/// The identity called `name`, or nullptr.
const IdentityAccess* FindIdentity(std::string_view name);

/// The organisation in every subject the rig's PKI issues.
inline constexpr std::string_view kPkiOrganization = "HIL rig";

/// The files one identity needs, in a PKI directory made by `hil-rig pki init`.
struct SecurityFiles {
  std::filesystem::path identity_ca;     ///< identity_ca.pem
  std::filesystem::path permissions_ca;  ///< permissions_ca.pem
  std::filesystem::path governance;      ///< governance.p7s (signed by the permissions CA)
  std::filesystem::path crl;             ///< crl.pem (the identity CA's revocation list)
  std::filesystem::path certificate;     ///< NAME/cert.pem (signed by the identity CA)
  std::filesystem::path private_key;     ///< NAME/key.pem
  std::filesystem::path permissions;     ///< NAME/permissions.p7s (signed by the permissions CA)
};

/// The files of identity `name` in PKI directory `dir` (absolute paths; nothing is read).
SecurityFiles FilesOf(const std::filesystem::path& dir, std::string_view name);

/// Where Cyclone's security plugins are (the folder of libdds_security_auth.so), found when the
/// project was configured.
std::string_view SecurityPluginDir();

/// The <Security> element of a Cyclone configuration for `files` (file: URIs, the three plugins).
std::string SecurityElement(const SecurityFiles& files);

/// `profile_xml` (a Cyclone configuration) with `security` inserted into each of its <Domain>
/// elements. Throws std::invalid_argument if it has no <Domain> element or already has a
/// <Security> element.
std::string WithSecurity(std::string_view profile_xml, std::string_view security);

/// Checks, before a participant is created, what Cyclone would refuse with a less clear message:
/// every file is readable; the certificate is signed by the identity CA, not revoked, and valid
/// at `now`; the key is the certificate's; the governance and permissions documents verify
/// against the permissions CA (untampered), and the permissions grant for the certificate's
/// subject is valid at `now`. Throws std::invalid_argument naming the file and what is wrong.
void CheckSecurityFiles(const SecurityFiles& files, std::chrono::system_clock::time_point now);

}  // namespace hil::dds
