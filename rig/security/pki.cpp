#include "rig/security/pki.hpp"

#include <cstdio>
#include <cstring>

#include "interfaces/dds/config.hpp"
#include "interfaces/time/clock.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <ctime>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace hil::rig {
namespace {

namespace fs = std::filesystem;

/// A grant starts this long before the moment it is issued, so that a host whose clock is a
/// little behind the issuing host's still accepts it.
constexpr std::chrono::hours kClockSkewAllowance{1};

/// The highest domain id Cyclone's access control plugin accepts in a governance or permissions
/// document (the rig's own range goes to 232).
constexpr int kMaxPkiDomain = 230;

std::string Subject(std::string_view cn) {
  return "/O=" + std::string(dds::kPkiOrganization) + "/CN=" + std::string(cn);
}
std::string SubjectName(std::string_view cn) {
  return "CN=" + std::string(cn) + ",O=" + std::string(dds::kPkiOrganization);
}

std::string XmlTime(std::chrono::system_clock::time_point t) {
  const std::time_t tt = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string LastLine(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

// Runs openssl with `args`, its output appended to dir/pki.log (after the command line).
void Openssl(const fs::path& dir, const std::string& openssl, const std::vector<std::string>& args) {
  const fs::path log = dir / "pki.log";
  {
    std::ofstream l(log, std::ios::app);
    l << "$ " << openssl;
    for (const std::string& a : args) l << ' ' << a;
    l << '\n';
  }
  std::vector<std::string> argv{openssl};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (std::string& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_APPEND | O_CREAT, 0600);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, openssl.c_str(), &fa, nullptr, cargv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0)
    throw std::runtime_error("pki: cannot run '" + openssl + "' (" + std::strerror(rc) +
                             "): install the openssl package");
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("pki: '" + openssl + " " + args.front() + "' failed: " + LastLine(log) + " (see " +
                             log.string() + ")");
}

void WriteText(const fs::path& p, std::string_view text,
               fs::perms perms = fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                                 fs::perms::others_read) {
  std::ofstream out(p, std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("pki: cannot write " + p.string());
  fs::permissions(p, perms);
}

// The identity CA's openssl configuration: its certificate database (revocation needs it), and
// the extensions of the CAs and of the participants' certificates.
std::string CaConfig(const fs::path& dir) {
  std::ostringstream c;
  c << "# The identity CA's configuration for openssl ca (made by hil-rig pki init).\n"
    << "[ ca ]\ndefault_ca = identity_ca\n\n"
    << "[ identity_ca ]\n"
    << "dir = " << dir.string() << "\n"
    << "database = $dir/ca/index.txt\nnew_certs_dir = $dir/ca/certs\n"
    << "certificate = $dir/identity_ca.pem\nprivate_key = $dir/identity_ca.key\n"
    << "serial = $dir/ca/serial\ncrlnumber = $dir/ca/crlnumber\n"
    << "default_md = sha256\ndefault_days = 365\ndefault_crl_days = 365\n"
    << "policy = policy_rig\nunique_subject = no\npreserve = yes\ncopy_extensions = none\n\n"
    << "[ policy_rig ]\norganizationName = supplied\ncommonName = supplied\n\n"
    << "[ req ]\ndistinguished_name = req_dn\n\n[ req_dn ]\n\n"
    << "[ v3_ca ]\nbasicConstraints = critical, CA:true\n"
    << "keyUsage = critical, keyCertSign, cRLSign, digitalSignature\n"
    << "subjectKeyIdentifier = hash\n\n"
    << "[ v3_participant ]\nbasicConstraints = CA:false\n"
    << "keyUsage = critical, digitalSignature, keyAgreement\n"
    << "subjectKeyIdentifier = hash\nauthorityKeyIdentifier = keyid\n";
  return c.str();
}

const std::vector<std::string> kEcKey = {"-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes"};

void MakeCa(const fs::path& dir, const std::string& openssl, std::string_view file, std::string_view cn, int days) {
  std::vector<std::string> a{"req", "-x509"};
  a.insert(a.end(), kEcKey.begin(), kEcKey.end());
  a.insert(a.end(),
           {"-config", (dir / "ca/openssl.cnf").string(), "-extensions", "v3_ca", "-keyout",
            (dir / (std::string(file) + ".key")).string(), "-out", (dir / (std::string(file) + ".pem")).string(),
            "-days", std::to_string(days), "-subj", Subject(cn), "-sha256"});
  Openssl(dir, openssl, a);
}

void Sign(const fs::path& dir, const std::string& openssl, const fs::path& xml, const fs::path& p7s) {
  Openssl(dir, openssl,
          {"smime", "-sign", "-text", "-in", xml.string(), "-out", p7s.string(), "-signer",
           (dir / "permissions_ca.pem").string(), "-inkey", (dir / "permissions_ca.key").string()});
}

void GenCrl(const fs::path& dir, const std::string& openssl) {
  Openssl(dir, openssl,
          {"ca", "-config", (dir / "ca/openssl.cnf").string(), "-gencrl", "-out", (dir / "crl.pem").string()});
}

struct Domains {
  int min = 0, max = 0;
};

Domains ReadDomains(const fs::path& dir) {
  std::ifstream in(dir / "ca/domains");
  Domains d;
  if (!(in >> d.min >> d.max))
    throw std::invalid_argument("pki: " + (dir / "ca/domains").string() +
                                " is missing or unreadable: not a PKI directory made by hil-rig pki init");
  return d;
}

void IssueIdentity(const fs::path& dir, const std::string& openssl, const dds::IdentityAccess& role,
                   std::string_view name, std::string_view cn, int days, Domains domains,
                   std::chrono::system_clock::time_point now) {
  const fs::path id = dir / std::string(name);
  fs::create_directories(id);
  std::vector<std::string> req{"req", "-new"};
  req.insert(req.end(), kEcKey.begin(), kEcKey.end());
  req.insert(req.end(), {"-config", (dir / "ca/openssl.cnf").string(), "-keyout", (id / "key.pem").string(), "-out",
                         (id / "cert.csr").string(), "-subj", Subject(cn)});
  Openssl(dir, openssl, req);
  Openssl(dir, openssl,
          {"ca", "-batch", "-config", (dir / "ca/openssl.cnf").string(), "-extensions", "v3_participant", "-notext",
           "-days", std::to_string(days), "-in", (id / "cert.csr").string(), "-out", (id / "cert.pem").string()});
  fs::remove(id / "cert.csr");
  fs::permissions(id / "key.pem", fs::perms::owner_read | fs::perms::owner_write);
  const auto from = now - kClockSkewAllowance;
  WriteText(id / "permissions.xml", PermissionsXml(role, SubjectName(cn), domains.min, domains.max, from,
                                                   from + std::chrono::hours(24 * days)));
  Sign(dir, openssl, id / "permissions.xml", id / "permissions.p7s");
}

void CheckName(std::string_view name) {
  const bool ok = !name.empty() && name.size() <= 64 &&
                  name.find_first_not_of(
                      "abcdefghijklmnopqrstuvwxyz"
                      "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") == std::string_view::npos &&
                  name.front() != '.' && name != "ca";
  if (!ok)
    throw std::invalid_argument("pki: identity name '" + std::string(name) +
                                "' is not valid: expected 1-64 letters, digits, '_', '-' or '.', not starting with "
                                "'.', and not \"ca\"");
}

}  // namespace

std::string GovernanceXml(int domain_min, int domain_max, DataProtection protection) {
  const char* kind = protection == DataProtection::kEncrypt ? "ENCRYPT" : "SIGN";
  std::ostringstream g;
  g << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<!-- The rig's domain governance (hil-rig pki init): only authenticated participants whose\n"
    << "     permissions allow it join; discovery, liveliness and every topic are protected. -->\n"
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
    << "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
       "omg_shared_ca_governance.xsd\">\n"
    << "  <domain_access_rules>\n    <domain_rule>\n"
    << "      <domains><id_range><min>" << domain_min << "</min><max>" << domain_max << "</max></id_range></domains>\n"
    << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
    << "      <enable_join_access_control>true</enable_join_access_control>\n"
    << "      <discovery_protection_kind>" << kind << "</discovery_protection_kind>\n"
    << "      <liveliness_protection_kind>" << kind << "</liveliness_protection_kind>\n"
    << "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
    << "      <topic_access_rules>\n        <topic_rule>\n"
    << "          <topic_expression>*</topic_expression>\n"
    << "          <enable_discovery_protection>true</enable_discovery_protection>\n"
    << "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
    << "          <enable_read_access_control>true</enable_read_access_control>\n"
    << "          <enable_write_access_control>true</enable_write_access_control>\n"
    << "          <metadata_protection_kind>" << kind << "</metadata_protection_kind>\n"
    << "          <data_protection_kind>" << kind << "</data_protection_kind>\n"
    << "        </topic_rule>\n      </topic_access_rules>\n"
    << "    </domain_rule>\n  </domain_access_rules>\n</dds>\n";
  return g.str();
}

std::string PermissionsXml(const dds::IdentityAccess& access, std::string_view subject, int domain_min, int domain_max,
                           std::chrono::system_clock::time_point not_before,
                           std::chrono::system_clock::time_point not_after) {
  std::ostringstream p;
  auto topics = [&p](const char* tag, const std::vector<std::string_view>& list) {
    if (list.empty()) return;
    p << "        <" << tag << ">\n          <topics>\n";
    for (std::string_view t : list) p << "            <topic>" << t << "</topic>\n";
    p << "          </topics>\n        </" << tag << ">\n";
  };
  p << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<!-- Permissions of " << access.what << " (hil-rig pki). -->\n"
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
    << "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
       "omg_shared_ca_permissions.xsd\">\n"
    << "  <permissions>\n    <grant name=\"" << access.name << "\">\n"
    << "      <subject_name>" << subject << "</subject_name>\n"
    << "      <validity><not_before>" << XmlTime(not_before) << "</not_before><not_after>" << XmlTime(not_after)
    << "</not_after></validity>\n"
    << "      <allow_rule>\n"
    << "        <domains><id_range><min>" << domain_min << "</min><max>" << domain_max
    << "</max></id_range></domains>\n";
  topics("publish", access.publish);
  topics("subscribe", access.subscribe);
  p << "      </allow_rule>\n      <default>DENY</default>\n    </grant>\n  </permissions>\n</dds>\n";
  return p.str();
}

void PkiInit(const PkiOptions& o, std::chrono::system_clock::time_point now) {
  if (o.dir.empty()) throw std::invalid_argument("pki init: no directory given");
  if (o.days < 1 || o.days > 36500)
    throw std::invalid_argument("pki init: --days " + std::to_string(o.days) + " is not valid: expected 1..36500");
  if (o.ca_days < o.days || o.ca_days > 36500)
    throw std::invalid_argument("pki init: --ca-days " + std::to_string(o.ca_days) +
                                " is not valid: expected --days (" + std::to_string(o.days) + ")..36500");
  if (o.domain_min < 0 || o.domain_max > kMaxPkiDomain || o.domain_min > o.domain_max)
    throw std::invalid_argument(
        "pki init: domains " + std::to_string(o.domain_min) + ".." + std::to_string(o.domain_max) +
        " are not valid: expected MIN..MAX within 0..230 (Cyclone's access control takes no higher domain id)");
  if (fs::exists(o.dir) && !fs::is_directory(o.dir))
    throw std::invalid_argument("pki init: " + o.dir.string() + " exists and is not a directory");
  if (fs::exists(o.dir) && !fs::is_empty(o.dir) && !o.force)
    throw std::invalid_argument("pki init: " + o.dir.string() +
                                " is not empty: give an empty or new directory, or --force to replace its PKI");
  const fs::path dir = fs::absolute(o.dir).lexically_normal();
  fs::create_directories(dir);
  if (o.force) {
    for (const char* f : {"ca", "pki.log"}) fs::remove_all(dir / f);
    for (const dds::IdentityAccess& i : dds::RigIdentities()) fs::remove_all(dir / std::string(i.name));
  }
  fs::permissions(dir, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec | fs::perms::others_read |
                           fs::perms::others_exec);
  fs::create_directories(dir / "ca/certs");
  WriteText(dir / "ca/openssl.cnf", CaConfig(dir));
  WriteText(dir / "ca/index.txt", "");
  WriteText(dir / "ca/serial", "1000\n");
  WriteText(dir / "ca/crlnumber", "1000\n");
  WriteText(dir / "ca/domains", std::to_string(o.domain_min) + " " + std::to_string(o.domain_max) + "\n");
  MakeCa(dir, o.openssl, "identity_ca", "HIL rig identity CA", o.ca_days);
  MakeCa(dir, o.openssl, "permissions_ca", "HIL rig permissions CA", o.ca_days);
  for (const char* k : {"identity_ca.key", "permissions_ca.key"})
    fs::permissions(dir / k, fs::perms::owner_read | fs::perms::owner_write);
  GenCrl(dir, o.openssl);
  WriteText(dir / "governance.xml", GovernanceXml(o.domain_min, o.domain_max, o.protection));
  Sign(dir, o.openssl, dir / "governance.xml", dir / "governance.p7s");
  for (const dds::IdentityAccess& i : dds::RigIdentities())
    IssueIdentity(dir, o.openssl, i, i.name, i.common_name, o.days, {o.domain_min, o.domain_max}, now);
}

void PkiIssue(const fs::path& dir_in, std::string_view name, std::string_view role, int days,
              std::chrono::system_clock::time_point now, const std::string& openssl) {
  CheckName(name);
  const dds::IdentityAccess* r = dds::FindIdentity(role);
  if (r == nullptr) {
    std::string roles;
    for (const dds::IdentityAccess& i : dds::RigIdentities())
      roles += (roles.empty() ? "" : ", ") + std::string(i.name);
    throw std::invalid_argument("pki issue: --role '" + std::string(role) + "' is not valid: expected one of " + roles);
  }
  if (days < 1 || days > 36500)
    throw std::invalid_argument("pki issue: --days " + std::to_string(days) + " is not valid: expected 1..36500");
  const fs::path dir = fs::absolute(dir_in).lexically_normal();
  const Domains d = ReadDomains(dir);
  if (fs::exists(dir / std::string(name) / "cert.pem"))
    throw std::invalid_argument("pki issue: identity '" + std::string(name) + "' exists in " + dir.string() +
                                " (revoke it first, or choose another name)");
  IssueIdentity(dir, openssl, *r, name, name, days, d, now);
}

void PkiRevoke(const fs::path& dir_in, std::string_view name, const std::string& openssl) {
  CheckName(name);
  const fs::path dir = fs::absolute(dir_in).lexically_normal();
  (void)ReadDomains(dir);
  const fs::path cert = dir / std::string(name) / "cert.pem";
  if (!fs::exists(cert))
    throw std::invalid_argument("pki revoke: no identity '" + std::string(name) + "' in " + dir.string());
  Openssl(dir, openssl, {"ca", "-config", (dir / "ca/openssl.cnf").string(), "-revoke", cert.string()});
  GenCrl(dir, openssl);
  fs::rename(dir / std::string(name), dir / ("revoked-" + std::string(name)));
}

std::pair<int, int> PkiDomains(const fs::path& dir) {
  const Domains d = ReadDomains(fs::absolute(dir).lexically_normal());
  return {d.min, d.max};
}

std::string SecuredProfile(const fs::path& dir, std::string_view name, std::string_view base_profile_xml) {
  return dds::WithSecurity(base_profile_xml, dds::SecurityElement(dds::FilesOf(dir, name)));
}

int RunPkiCommand(const PkiCommand& c) {
  try {
    const auto now = std::chrono::system_clock::time_point(
        std::chrono::duration_cast<std::chrono::system_clock::duration>(time::WallClock().Now()));
    switch (c.action) {
      case PkiCommand::kInit: {
        PkiOptions o = c.init;
        int lo = -1, hi = -1;
        char extra = 0;
        if (std::sscanf(c.domains.c_str(), "%d-%d%c", &lo, &hi, &extra) != 2 || lo < 0 || hi > kMaxPkiDomain || lo > hi)
          throw std::invalid_argument("pki init: --domains '" + c.domains +
                                      "' is not valid: expected MIN-MAX with 0 <= MIN <= MAX <= 230");
        o.domain_min = lo;
        o.domain_max = hi;
        o.protection = c.protection == "sign" ? DataProtection::kSign : DataProtection::kEncrypt;
        PkiInit(o, now);
        std::printf("pki: made the rig's PKI in %s: identity and permissions CAs, crl.pem, governance.p7s, and",
                    fs::absolute(o.dir).lexically_normal().c_str());
        for (const dds::IdentityAccess& i : dds::RigIdentities()) std::printf(" %s/", std::string(i.name).c_str());
        std::printf("\npki: set `dds: {security: %s}` in a rig file to run the rig secured\n", o.dir.c_str());
        return 0;
      }
      case PkiCommand::kIssue:
        PkiIssue(c.dir, c.name, c.role, c.days, now);
        std::printf("pki: issued %s (permissions of %s, %d days) in %s/%s\n", c.name.c_str(), c.role.c_str(), c.days,
                    c.dir.c_str(), c.name.c_str());
        return 0;
      case PkiCommand::kRevoke:
        PkiRevoke(c.dir, c.name);
        std::printf("pki: revoked %s: %s/crl.pem lists it; its files are in %s/revoked-%s\n", c.name.c_str(),
                    c.dir.c_str(), c.dir.c_str(), c.name.c_str());
        return 0;
      case PkiCommand::kProfile: {
        if (!fs::exists(c.dir / c.name / "cert.pem"))
          throw std::invalid_argument("pki profile: no identity '" + c.name + "' in " + c.dir.string());
        const std::string xml = SecuredProfile(c.dir, c.name, dds::ProfileXml(dds::DdsConfig{0, c.base}));
        dds::CheckSecurityFiles(dds::FilesOf(c.dir, c.name), now);
        if (c.out.empty()) {
          std::fputs(xml.c_str(), stdout);
        } else {
          WriteText(c.out, xml, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
          std::printf("pki: wrote the profile of %s to %s\n", c.name.c_str(), c.out.c_str());
        }
        return 0;
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-rig: %s\n", e.what());
    return 2;
  }
  return 2;
}

}  // namespace hil::rig
