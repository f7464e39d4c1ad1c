// `hil-rig pki`: the public-key infrastructure of a secured rig (docs/operating.md, "DDS
// Security"), made with the `openssl` command. A PKI directory holds an identity CA (it signs each
// participant's certificate, and its revocation list says which are withdrawn), a permissions CA
// (it signs the governance document and each identity's permissions document), and one folder per
// identity with its certificate, key and permissions (interfaces/dds/security.hpp,
// RigIdentities()).
#pragma once

#include <chrono>
#include <filesystem>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>

#include "interfaces/dds/security.hpp"

namespace hil::rig {

/// How the governance document protects the topics' data (and, with it, discovery, liveliness
/// and the topics' metadata).
enum class DataProtection { kSign, kEncrypt };

struct PkiOptions {
  std::filesystem::path dir;  ///< made if absent; must be empty unless `force`
  int ca_days = 3650;         ///< validity of the two CAs, days
  int days = 365;             ///< validity of each certificate and permissions grant, days
  int domain_min = 0;         ///< the DDS domains the documents cover (every rig domain by default)
  int domain_max = 230;       // Cyclone's access control takes domain ids up to 230
  DataProtection protection = DataProtection::kEncrypt;
  bool force = false;               ///< replace the PKI files in a non-empty `dir`
  std::string openssl = "openssl";  ///< the openssl command
};

/// Makes a complete PKI in `o.dir`: both CAs, the revocation list, the signed governance document,
/// and every identity of RigIdentities() with its certificate, key and signed permissions. `now`
/// starts the validity of the grants. Each openssl command is appended to `o.dir`/pki.log with its
/// output. Throws std::invalid_argument for bad options or a non-empty dir, std::runtime_error
/// (naming the command and its output's last line) when openssl fails.
void PkiInit(const PkiOptions& o, std::chrono::system_clock::time_point now);

/// Issues identity `name` (a new folder in `dir`; certificate CN = `name`) with the permissions of
/// rig identity `role` (e.g. a real cabinet as "master"), valid `days` from `now`.
void PkiIssue(const std::filesystem::path& dir, std::string_view name, std::string_view role, int days,
              std::chrono::system_clock::time_point now, const std::string& openssl = "openssl");

/// Revokes the certificate of identity `name` in `dir` and re-issues the revocation list: every
/// participant refuses it from its next start.
void PkiRevoke(const std::filesystem::path& dir, std::string_view name, const std::string& openssl = "openssl");

/// The governance document of a rig (not signed): no unauthenticated participants, join access
/// control, discovery and liveliness protected, every topic's data and metadata signed or
/// encrypted, read and write access controlled.
std::string GovernanceXml(int domain_min, int domain_max, DataProtection protection);

/// The permissions document of one identity (not signed): one grant for subject `subject` (e.g.
/// "CN=hil-master,O=HIL rig"), valid [not_before, not_after], allowing exactly `access`'s topics on
/// the domains, denying everything else.
std::string PermissionsXml(const dds::IdentityAccess& access, std::string_view subject, int domain_min, int domain_max,
                           std::chrono::system_clock::time_point not_before,
                           std::chrono::system_clock::time_point not_after);

/// The Cyclone profile of identity `name` of PKI `dir`: `base_profile_xml` with its <Security>.
std::string SecuredProfile(const std::filesystem::path& dir, std::string_view name, std::string_view base_profile_xml);

/// The DDS domains PKI `dir`'s documents cover, [first, second]. Throws std::invalid_argument if
/// `dir` is not a PKI directory.
std::pair<int, int> PkiDomains(const std::filesystem::path& dir);

/// `hil-rig pki init|issue|revoke|profile` as parsed from the command line.
struct PkiCommand {
  enum Action { kInit, kIssue, kRevoke, kProfile } action = kInit;
  PkiOptions init;                     ///< init: dir, days, ca_days, force
  std::string domains = "0-230";       ///< init: MIN-MAX
  std::string protection = "encrypt";  ///< init: encrypt or sign
  std::filesystem::path dir;           ///< issue, revoke, profile
  std::string name, role;              ///< issue, revoke, profile: the identity; issue: its role
  int days = 365;                      ///< issue
  std::string base = "loopback";       ///< profile: the profile to secure
  std::string out;                     ///< profile: the file to write (empty: standard output)
};

/// Runs a `hil-rig pki` command on the wall clock; prints what it made. Returns the exit code: 0,
/// or 2 (with one line on stderr naming what is wrong) for bad input or a failed openssl.
int RunPkiCommand(const PkiCommand& c);

}  // namespace hil::rig
