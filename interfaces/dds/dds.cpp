#include "interfaces/dds/dds.hpp"

#include <time.h>

#include <map>
#include <mutex>
#include <stdexcept>

namespace hil::dds {
namespace {

// One Cyclone domain per domain id per process, shared by the process's participants.
struct DomainRef {
  dds_entity_t domain = 0;
  int users = 0;
};
std::mutex g_domains_mutex;
std::map<int, DomainRef>& Domains() {
  static std::map<int, DomainRef> d;
  return d;
}

// Returns true when the profile turns DDS Security on.
bool AcquireDomain(const DdsConfig& c) {
  const std::string xml = ProfileXml(c);  // validates c
  std::lock_guard<std::mutex> lock(g_domains_mutex);
  DomainRef& ref = Domains()[c.domain_id];
  if (ref.users == 0) {
    const dds_entity_t d = dds_create_domain(static_cast<dds_domainid_t>(c.domain_id), xml.c_str());
    if (d < 0) {
      Domains().erase(c.domain_id);
      throw DdsError("dds_create_domain", d, "domain " + std::to_string(c.domain_id) + ", profile " + c.profile);
    }
    ref.domain = d;
  }
  ++ref.users;
  return xml.find("<Security>") != std::string::npos;
}

void ReleaseDomain(int domain_id) noexcept {
  std::lock_guard<std::mutex> lock(g_domains_mutex);
  auto it = Domains().find(domain_id);
  if (it == Domains().end()) return;
  if (--it->second.users == 0) {
    dds_delete(it->second.domain);
    Domains().erase(it);
  }
}

}  // namespace

Participant::Participant(const DdsConfig& config) {
  const bool secured = AcquireDomain(config);
  const dds_entity_t p = dds_create_participant(static_cast<dds_domainid_t>(config.domain_id), nullptr, nullptr);
  if (p < 0) {
    ReleaseDomain(config.domain_id);
    throw DdsError("dds_create_participant", p,
                   "domain " + std::to_string(config.domain_id) +
                       (secured ? "; DDS Security refused the participant: Cyclone's line above names the file "
                                  "(certificate, key, governance or permissions); `hil-rig pki profile DIR NAME` "
                                  "checks them"
                                : ""));
  }
  participant_ = Entity(p);
  domain_id_ = config.domain_id;
}

Participant::~Participant() { Release(); }

Participant& Participant::operator=(Participant&& o) noexcept {
  if (this != &o) {
    Release();
    participant_ = std::move(o.participant_);
    domain_id_ = std::exchange(o.domain_id_, -1);
  }
  return *this;
}

void Participant::Release() noexcept {
  participant_.Reset();
  if (domain_id_ >= 0) ReleaseDomain(domain_id_);
  domain_id_ = -1;
}

namespace detail {
bool WaitStatus(dds_entity_t participant, dds_entity_t entity, std::uint32_t status, std::chrono::nanoseconds timeout) {
  Check(dds_set_status_mask(entity, status), "dds_set_status_mask");
  Entity ws(Check(dds_create_waitset(participant), "dds_create_waitset"));
  Check(dds_waitset_attach(ws.get(), entity, 0), "dds_waitset_attach");
  const dds_return_t n = Check(dds_waitset_wait(ws.get(), nullptr, 0, Timeout(timeout)), "dds_waitset_wait");
  std::uint32_t st = 0;
  dds_take_status(entity, &st, status);
  return n > 0;
}
}  // namespace detail

WaitSet::WaitSet(const Participant& p) {
  ws_ = Entity(Check(dds_create_waitset(p.get()), "dds_create_waitset"));
  guard_ = Entity(Check(dds_create_guardcondition(p.get()), "dds_create_guardcondition"));
  Check(dds_waitset_attach(ws_.get(), guard_.get(), kWakeToken), "dds_waitset_attach");
}

std::span<const dds_attach_t> WaitSet::Wait(std::chrono::nanoseconds timeout) {
  const dds_return_t n =
      Check(dds_waitset_wait(ws_.get(), triggered_.data(), triggered_.size(), Timeout(timeout)), "dds_waitset_wait");
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(n), triggered_.size());
  for (std::size_t i = 0; i < k; ++i)
    if (triggered_[i] == kWakeToken) {
      bool was = false;
      dds_take_guardcondition(guard_.get(), &was);
    }
  return {triggered_.data(), k};
}

void WaitSet::Wake() { Check(dds_set_guardcondition(guard_.get(), true), "dds_set_guardcondition"); }

}  // namespace hil::dds
