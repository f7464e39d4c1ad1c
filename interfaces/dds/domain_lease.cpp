#include "interfaces/dds/domain_lease.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace hil::dds {
namespace {

std::string LockPath(const std::string& dir, int id) { return dir + "/hil-dds-domain-" + std::to_string(id) + ".lock"; }

// The lock of one id, or -1 if another process holds it. Throws when the file cannot be opened.
int TryLock(const std::string& dir, int id) {
  const std::string path = LockPath(dir, id);
  // Read-only is enough for flock, so a file another user created serves everyone.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0)
    throw std::runtime_error("DDS domain lease: cannot open '" + path + "': " + std::strerror(errno) +
                             " (set HIL_DOMAIN_LEASE_DIR to a writable folder)");
  if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return fd;
  const int err = errno;
  ::close(fd);
  if (err == EWOULDBLOCK) return -1;
  throw std::runtime_error("DDS domain lease: flock on '" + path + "': " + std::strerror(err));
}

// The local ports of the bound UDP sockets of this host (IPv4 and IPv6).
std::set<int> BoundUdpPorts() {
  std::set<int> ports;
  for (const char* table : {"/proc/net/udp", "/proc/net/udp6"}) {
    std::ifstream f(table);
    std::string line;
    std::getline(f, line);  // the header
    while (std::getline(f, line)) {
      std::istringstream in(line);
      std::string slot, local;
      if (!(in >> slot >> local)) continue;
      const std::size_t colon = local.rfind(':');
      if (colon == std::string::npos) continue;
      ports.insert(static_cast<int>(std::strtol(local.c_str() + colon + 1, nullptr, 16)));
    }
  }
  return ports;
}

bool InUse(const std::set<int>& bound, int id) {
  const auto any_in = [&](int lo, int hi) {
    const auto it = bound.lower_bound(lo);
    return it != bound.end() && *it <= hi;
  };
  return any_in(7400 + 250 * id, 7400 + 250 * id + 249) || any_in(20000 + 4 * id, 20000 + 4 * id + 3);
}

}  // namespace

bool DomainPortsInUse(int id) { return InUse(BoundUdpPorts(), id); }

std::string DomainLeaseDir(const std::string& dir) {
  if (!dir.empty()) return dir;
  const char* env = std::getenv("HIL_DOMAIN_LEASE_DIR");
  return env && *env ? std::string(env) : std::string("/tmp");
}

DomainLease DomainLease::Acquire(const DomainLeaseOptions& o) {
  const int span = o.highest - o.lowest + 1;
  if (o.lowest < 0 || o.highest > 232 || o.count < 1 || o.count > span)
    throw std::invalid_argument("DDS domain lease: " + std::to_string(o.count) + " ids of " + std::to_string(o.lowest) +
                                ".." + std::to_string(o.highest) + " (expected 1 or more ids within 0..232)");
  const std::string dir = DomainLeaseDir(o.dir);
  const int starts = span - o.count + 1;
  const int offset = static_cast<int>(::getpid() % starts);
  const std::set<int> bound = o.skip_in_use ? BoundUdpPorts() : std::set<int>{};
  for (int i = 0; i < starts; ++i) {
    const int first = o.lowest + (offset + i) % starts;
    std::vector<int> fds;
    for (int id = first; id < first + o.count; ++id) {
      if (o.skip_in_use && InUse(bound, id)) break;
      const int fd = TryLock(dir, id);
      if (fd < 0) break;
      fds.push_back(fd);
    }
    if (static_cast<int>(fds.size()) == o.count) return DomainLease(first, std::move(fds));
    for (int fd : fds) ::close(fd);
  }
  throw std::runtime_error("DDS domain lease: no " + std::to_string(o.count) + " free consecutive ids in " +
                           std::to_string(o.lowest) + ".." + std::to_string(o.highest) + " (each is locked in " + dir +
                           " or has its UDP ports bound)");
}

DomainLease::DomainLease(DomainLease&& other) noexcept
    : first_(std::exchange(other.first_, -1)), fds_(std::exchange(other.fds_, {})) {}

DomainLease& DomainLease::operator=(DomainLease&& other) noexcept {
  if (this != &other) {
    Release();
    first_ = std::exchange(other.first_, -1);
    fds_ = std::exchange(other.fds_, {});
  }
  return *this;
}

DomainLease::~DomainLease() { Release(); }

void DomainLease::Inherit() {
  for (int fd : fds_) ::fcntl(fd, F_SETFD, 0);
}

void DomainLease::Release() noexcept {
  for (int fd : fds_) ::close(fd);
  fds_.clear();
}

}  // namespace hil::dds
