// DDS domain ids leased per process, so that runs and tests on one host (several build trees at
// once included) never share a domain, nor the CAN UDP ports the rig derives from it. A lease is
// an exclusive flock(2) on one file per domain id, <dir>/hil-dds-domain-<id>.lock, held while
// the lease lives and dropped by the kernel when the holding process ends, however it ends.
// Who takes one: hil-rig when no --domain is given, each DDS unit test process, and
// hil-domain-lease (domain_lease_main.cpp), which holds one for a shell-script test's life.
#pragma once

#include <string>
#include <vector>

namespace hil::dds {

/// Where and what to lease.
struct DomainLeaseOptions {
  int count = 1;      ///< consecutive domain ids: first() .. first() + count - 1
  int lowest = 1;     ///< the range leased from (Cyclone's default port mapping admits 0..232;
  int highest = 232;  ///< 0, the default domain of any DDS program, is left out)
  std::string dir;    ///< the lock files' folder; empty: $HIL_DOMAIN_LEASE_DIR, else /tmp
  /// Skips an id whose UDP ports someone has bound without a lease (a program given a fixed
  /// --domain): Cyclone's discovery and data ports of the id (7400 + 250 x id .. + 249) and the
  /// rig's CAN ports (20000 + 4 x id .. + 3), as /proc/net/udp and udp6 list them.
  bool skip_in_use = true;
};

/// A block of consecutive DDS domain ids held by this process. Move-only; released when
/// destroyed. The lock files are not inherited by programs this process starts (close-on-exec)
/// unless Inherit() says so.
class DomainLease {
 public:
  /// Leases the first free block, searching from a point derived from the process id (so that
  /// processes starting at once rarely try the same ids). Throws std::runtime_error naming the
  /// range and the folder when every id is held, or the folder cannot hold lock files.
  static DomainLease Acquire(const DomainLeaseOptions& options = {});

  DomainLease(DomainLease&& other) noexcept;
  DomainLease& operator=(DomainLease&& other) noexcept;
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;
  ~DomainLease();

  /// The first leased domain id.
  int first() const { return first_; }
  /// How many consecutive ids are leased.
  int count() const { return static_cast<int>(fds_.size()); }
  /// Keeps the locks open across exec, so that a program this process becomes holds them.
  void Inherit();

 private:
  DomainLease(int first, std::vector<int> fds) : first_(first), fds_(std::move(fds)) {}
  void Release() noexcept;

  int first_ = -1;
  std::vector<int> fds_;  ///< one open lock file per id, each flock'ed LOCK_EX
};

/// The lock files' folder for `dir` (DomainLeaseOptions::dir's rule).
std::string DomainLeaseDir(const std::string& dir = "");

/// True if a UDP port of domain `id` (DomainLeaseOptions::skip_in_use) is bound on this host.
bool DomainPortsInUse(int id);

}  // namespace hil::dds
