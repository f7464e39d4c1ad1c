// A C++ RAII layer over Cyclone DDS's C API for the types of idl/hil.idl.
//
// - Every class owns one dds entity; moves, never copies; the destructor deletes the entity.
// - Every failing dds_* call throws DdsError (the call and dds_strretcode's text).
// - Not thread-safe per object: one thread per Reader/Writer (WaitSet::Wake is the exception).
// - Writes and takes do not allocate on the C++ heap in steady state: samples are fixed-size
//   (bounded strings), takes fill caller-owned storage, loans are returned by Loan's destructor.
// - Waits take a timeout: nothing here sleeps or blocks forever.
#pragma once

#include <dds/dds.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <utility>

#include "interfaces/dds/config.hpp"
#include "interfaces/dds/error.hpp"
#include "interfaces/dds/qos.hpp"
#include "interfaces/dds/topics.hpp"
#include "interfaces/dds/validate.hpp"
#include "interfaces/time/clock.hpp"
#include "interfaces/time/deadline.hpp"

namespace hil::dds {

/// Relative Cyclone timeout from a std duration (negative: 0).
inline dds_duration_t Timeout(std::chrono::nanoseconds d) {
  return d.count() < 0 ? 0 : static_cast<dds_duration_t>(d.count());
}

/// An owned dds entity handle.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t e) : e_(e) {}
  ~Entity() { Reset(); }
  Entity(Entity&& o) noexcept : e_(std::exchange(o.e_, 0)) {}
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) {
      Reset();
      e_ = std::exchange(o.e_, 0);
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  dds_entity_t get() const noexcept { return e_; }
  explicit operator bool() const noexcept { return e_ > 0; }
  void Reset() noexcept {
    if (e_ > 0) dds_delete(e_);
    e_ = 0;
  }

 private:
  dds_entity_t e_ = 0;
};

/// A domain participant. The domain is created from the DdsConfig's profile XML with
/// dds_create_domain (no environment variable); participants of one process on one domain id
/// share that domain (the first one's profile applies).
class Participant {
 public:
  explicit Participant(const DdsConfig& config);
  ~Participant();
  Participant(Participant&& o) noexcept
      : participant_(std::move(o.participant_)), domain_id_(std::exchange(o.domain_id_, -1)) {}
  Participant& operator=(Participant&& o) noexcept;
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t get() const noexcept { return participant_.get(); }
  int domain_id() const noexcept { return domain_id_; }

 private:
  void Release() noexcept;
  Entity participant_;
  int domain_id_ = -1;
};

template <HilTopic T>
class Topic {
 public:
  explicit Topic(const Participant& p) {
    Qos qos(TopicTraits<T>::kKind);
    topic_ = Entity(
        CheckOnTopic(dds_create_topic(p.get(), TopicTraits<T>::descriptor(), TopicTraits<T>::kName, qos.get(), nullptr),
                     "dds_create_topic", TopicTraits<T>::kName));
  }
  dds_entity_t get() const noexcept { return topic_.get(); }
  static constexpr const char* name() { return TopicTraits<T>::kName; }

 private:
  Entity topic_;
};

namespace detail {
/// Waits until `entity`'s `status` triggers (or the timeout passes); true if it triggered.
bool WaitStatus(dds_entity_t participant, dds_entity_t entity, std::uint32_t status, std::chrono::nanoseconds timeout);

/// Waits on `status` of `entity` until count() >= n or the timeout passes; true if reached.
template <typename Count>
bool WaitForCount(dds_entity_t participant, dds_entity_t entity, std::uint32_t status, std::uint32_t n,
                  std::chrono::nanoseconds timeout, Count count) {
  const time::Deadline deadline(timeout);
  while (count() < n) {
    const time::Nanoseconds left = deadline.Left();
    if (left.count() == 0) return false;
    WaitStatus(participant, entity, status, left);
  }
  return true;
}
}  // namespace detail

template <HilTopic T>
class Writer {
 public:
  /// The topic kind's QoS (qos.hpp); a stream writer is reliable (kStreamReliable), so that
  /// best-effort readers (real time) and reliable ones (lockstep) both match it.
  Writer(const Participant& p, const Topic<T>& t)
      : Writer(p, t,
               Qos(TopicTraits<T>::kKind == TopicKind::kStream ? TopicKind::kStreamReliable : TopicTraits<T>::kKind)) {}
  Writer(const Participant& p, const Topic<T>& t, const Qos& qos) : participant_(p.get()) {
    writer_ = Entity(CheckOnTopic(dds_create_writer(p.get(), t.get(), qos.get(), nullptr), "dds_create_writer",
                                  TopicTraits<T>::kName));
  }

  /// Writes the sample as it is.
  void Write(const T& s) { Check(dds_write(writer_.get(), &s), "dds_write"); }

  /// Stamps seq (+1 per call) and publish_time_ns, then writes. The publish time comes from
  /// the caller's clock (interfaces/time): the transport reads no clock of its own.
  void Publish(T& s, time::Nanoseconds publish_time) {
    s.seq = ++seq_;
    s.publish_time_ns = time::ToWire(publish_time);
    Write(s);
  }

  /// Lockstep start (docs/icd.md, "Priming"): writes the priming sample, T{} with seq 0, which
  /// every Reader drops (counting it, see Reader::WaitForPrime). A reader that has received it
  /// is in a working reliable session with this writer and gets every sample written after it;
  /// with Cyclone 0.10 a reader that has merely matched can lose the first samples.
  void WritePrime() {
    T s{};
    s.seq = 0;
    Write(s);
  }

  /// Disposes the instance of a keyed sample.
  void Dispose(const T& s) { Check(dds_dispose(writer_.get(), &s), "dds_dispose"); }

  std::uint32_t MatchedReaders() const {
    dds_publication_matched_status_t st;
    Check(dds_get_publication_matched_status(writer_.get(), &st), "dds_get_publication_matched_status");
    return st.current_count;
  }

  /// True once at least n readers match, false at the timeout.
  bool WaitForReaders(std::uint32_t n, std::chrono::nanoseconds timeout) {
    return detail::WaitForCount(participant_, writer_.get(), DDS_PUBLICATION_MATCHED_STATUS, n, timeout,
                                [this] { return MatchedReaders(); });
  }

  /// True once every matched reliable reader acknowledged every sample written, false at the
  /// timeout (before a writer that is about to go away).
  bool WaitForAcks(std::chrono::nanoseconds timeout) {
    return dds_wait_for_acks(writer_.get(), timeout.count()) == DDS_RETCODE_OK;
  }

  std::uint64_t seq() const noexcept { return seq_; }
  dds_entity_t get() const noexcept { return writer_.get(); }

 private:
  dds_entity_t participant_;
  Entity writer_;
  std::uint64_t seq_ = 0;
};

struct ReaderOptions {
  bool validate = true;  ///< reject (count, never hand over) samples that fail Validate()
};

inline constexpr int kMaxBatch = 64;

/// Loaned samples of one take; returns the loan when destroyed. Only `usable(i)` samples are
/// valid data that passed validation.
template <HilTopic T>
class Loan {
 public:
  Loan() = default;
  ~Loan() { Return(); }
  Loan(Loan&& o) noexcept : reader_(std::exchange(o.reader_, 0)), n_(std::exchange(o.n_, 0)) {
    ptrs_ = o.ptrs_;
    infos_ = o.infos_;
    usable_ = o.usable_;
  }
  Loan& operator=(Loan&& o) noexcept {
    if (this != &o) {
      Return();
      reader_ = std::exchange(o.reader_, 0);
      n_ = std::exchange(o.n_, 0);
      ptrs_ = o.ptrs_;
      infos_ = o.infos_;
      usable_ = o.usable_;
    }
    return *this;
  }
  Loan(const Loan&) = delete;
  Loan& operator=(const Loan&) = delete;

  int size() const noexcept { return n_; }
  const T& operator[](int i) const noexcept { return *static_cast<const T*>(ptrs_[i]); }
  const dds_sample_info_t& info(int i) const noexcept { return infos_[i]; }
  bool usable(int i) const noexcept { return usable_[i]; }

 private:
  template <HilTopic>
  friend class Reader;
  void Return() noexcept {
    if (reader_ > 0 && n_ > 0) dds_return_loan(reader_, ptrs_.data(), n_);
    n_ = 0;
  }
  dds_entity_t reader_ = 0;
  int n_ = 0;
  std::array<void*, kMaxBatch> ptrs_{};
  std::array<dds_sample_info_t, kMaxBatch> infos_{};
  std::array<bool, kMaxBatch> usable_{};
};

template <HilTopic T>
class Reader {
 public:
  Reader(const Participant& p, const Topic<T>& t, ReaderOptions o = {}) : Reader(p, t, Qos(TopicTraits<T>::kKind), o) {}
  Reader(const Participant& p, const Topic<T>& t, const Qos& qos, ReaderOptions o = {})
      : participant_(p.get()), options_(o) {
    reader_ = Entity(CheckOnTopic(dds_create_reader(p.get(), t.get(), qos.get(), nullptr), "dds_create_reader",
                                  TopicTraits<T>::kName));
    condition_ = Entity(Check(dds_create_readcondition(reader_.get(), DDS_ANY_STATE), "dds_create_readcondition"));
  }

  /// Takes up to out.size() (at most kMaxBatch) samples into caller-owned storage; returns how
  /// many usable ones are in out[0..n) (infos, if given, alongside). Disposals/unregistrations
  /// and rejected samples are dropped (rejected ones counted).
  std::size_t Take(std::span<T> out, std::span<dds_sample_info_t> infos = {}) {
    return TakeKept(out, infos, [this](const T& s, const dds_sample_info_t& si) { return Accept(s, si); });
  }

  /// Takes up to out.size() (at most kMaxBatch) samples with data into out[0..n) without judging
  /// them (no counter moves, priming samples and invalid ones included): for a taker on another
  /// thread (QueuedReader's ReaderThread), whose consumer then calls Admit() on each.
  std::size_t TakeUnjudged(std::span<T> out) {
    // Disposals and unregistrations carry no data.
    return TakeKept(out, {}, [](const T&, const dds_sample_info_t& si) { return si.valid_data; });
  }

  /// Judges a sample with data as Take() does, counting it: false for a priming sample (primes())
  /// and, with validation on, for one that fails Validate() (rejected(), last_rejection()).
  bool Admit(const T& s) noexcept {
    if (s.seq == 0) {  // a priming sample (Writer::WritePrime): not data
      ++primes_;
      primed_ = true;
      return false;
    }
    if (options_.validate) {
      const Validation v = Validate(s);
      if (!v.ok()) {
        ++rejected_;
        last_rejection_ = v;
        return false;
      }
    }
    ++accepted_;
    return true;
  }

  /// Takes one usable sample into `out`; false if none is available.
  bool TakeOne(T& out, dds_sample_info_t* info = nullptr) {
    for (;;) {
      void* p = &out;
      dds_sample_info_t si;
      const int n = Check(dds_take(reader_.get(), &p, &si, 1, 1), "dds_take");
      if (n == 0) return false;
      if (Accept(out, si)) {
        if (info) *info = si;
        return true;
      }
    }
  }

  /// Takes up to max samples on loan (no copy).
  Loan<T> TakeLoaned(int max = kMaxBatch) {
    Loan<T> loan;
    max = std::clamp(max, 1, kMaxBatch);
    loan.ptrs_[0] = nullptr;
    const int n = Check(dds_take(reader_.get(), loan.ptrs_.data(), loan.infos_.data(), max, max), "dds_take");
    loan.reader_ = reader_.get();
    loan.n_ = n;
    for (int i = 0; i < n; ++i) loan.usable_[i] = Accept(loan[i], loan.infos_[i]);
    return loan;
  }

  /// Waits (without sleeping) until data is available or the timeout passes.
  bool WaitForData(std::chrono::nanoseconds timeout) {
    Entity ws(Check(dds_create_waitset(participant_), "dds_create_waitset"));
    Check(dds_waitset_attach(ws.get(), condition_.get(), 0), "dds_waitset_attach");
    return Check(dds_waitset_wait(ws.get(), nullptr, 0, Timeout(timeout)), "dds_waitset_wait") > 0;
  }

  std::uint32_t MatchedWriters() const {
    dds_subscription_matched_status_t st;
    Check(dds_get_subscription_matched_status(reader_.get(), &st), "dds_get_subscription_matched_status");
    return st.current_count;
  }

  /// True once a writer's priming sample (seq 0, Writer::WritePrime) has arrived, false at the
  /// timeout. It looks without taking: the samples that came with it stay for Take.
  bool WaitForPrime(std::chrono::nanoseconds timeout) {
    Entity unread(Check(dds_create_readcondition(
                            reader_.get(), DDS_NOT_READ_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ANY_INSTANCE_STATE),
                        "dds_create_readcondition"));
    Entity ws(Check(dds_create_waitset(participant_), "dds_create_waitset"));
    Check(dds_waitset_attach(ws.get(), unread.get(), 0), "dds_waitset_attach");
    const time::Deadline deadline(timeout);
    for (;;) {
      if (primed_ || ReadPrime()) return true;
      const time::Nanoseconds left = deadline.Left();
      if (left.count() == 0) return false;
      Check(dds_waitset_wait(ws.get(), nullptr, 0, Timeout(left)), "dds_waitset_wait");
    }
  }
  /// Priming samples taken (and dropped).
  std::uint64_t primes() const noexcept { return primes_; }

  /// True once at least n writers match, false at the timeout.
  bool WaitForWriters(std::uint32_t n, std::chrono::nanoseconds timeout) {
    return detail::WaitForCount(participant_, reader_.get(), DDS_SUBSCRIPTION_MATCHED_STATUS, n, timeout,
                                [this] { return MatchedWriters(); });
  }

  std::uint64_t rejected() const noexcept { return rejected_; }
  std::uint64_t accepted() const noexcept { return accepted_; }
  /// The last rejected sample's first bad field.
  const Validation& last_rejection() const noexcept { return last_rejection_; }
  dds_entity_t get() const noexcept { return reader_.get(); }
  /// A read condition (any state) for WaitSet.
  dds_entity_t condition() const noexcept { return condition_.get(); }

 private:
  bool Accept(const T& s, const dds_sample_info_t& si) noexcept { return si.valid_data && Admit(s); }

  // Takes into out[0..n) the samples for which keep(sample, info) holds, packed to the front
  // (infos alongside, if given).
  template <typename Keep>
  std::size_t TakeKept(std::span<T> out, std::span<dds_sample_info_t> infos, Keep keep) {
    const int max = static_cast<int>(std::min<std::size_t>(out.size(), kMaxBatch));
    if (max == 0) return 0;
    for (;;) {
      for (int i = 0; i < max; ++i) ptrs_[i] = &out[i];
      const int n = Check(dds_take(reader_.get(), ptrs_.data(), infos_.data(), max, max), "dds_take");
      std::size_t k = 0;
      for (int i = 0; i < n; ++i) {
        if (!keep(out[i], infos_[i])) continue;
        if (k != static_cast<std::size_t>(i)) std::memcpy(&out[k], &out[i], sizeof(T));
        if (k < infos.size()) infos[k] = infos_[i];
        ++k;
      }
      // A full batch of only dropped samples may hide kept ones behind it: take again.
      if (k > 0 || n < max) return k;
    }
  }

  dds_entity_t participant_;
  ReaderOptions options_;
  Entity reader_;
  Entity condition_;
  std::array<void*, kMaxBatch> ptrs_{};
  std::array<dds_sample_info_t, kMaxBatch> infos_{};
  // Reads the unread samples (on loan, without taking them) for a priming one.
  bool ReadPrime() {
    std::array<void*, kMaxBatch> ptrs{};
    std::array<dds_sample_info_t, kMaxBatch> infos{};
    const int n = Check(dds_read_mask(reader_.get(), ptrs.data(), infos.data(), kMaxBatch, kMaxBatch,
                                      DDS_NOT_READ_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ANY_INSTANCE_STATE),
                        "dds_read_mask");
    bool found = false;
    for (int i = 0; i < n; ++i)
      if (infos[i].valid_data && static_cast<const T*>(ptrs[i])->seq == 0) found = true;
    if (n > 0) dds_return_loan(reader_.get(), ptrs.data(), n);
    if (found) primed_ = true;
    return found;
  }

  std::uint64_t rejected_ = 0;
  std::uint64_t accepted_ = 0;
  std::uint64_t primes_ = 0;
  bool primed_ = false;
  Validation last_rejection_;
};

/// Waits on several readers at once, with a deadline; never sleeps.
class WaitSet {
 public:
  explicit WaitSet(const Participant& p);
  WaitSet(WaitSet&&) noexcept = default;
  WaitSet& operator=(WaitSet&&) noexcept = default;

  /// `token` comes back from Wait() when this reader has data.
  template <HilTopic T>
  void Attach(const Reader<T>& r, dds_attach_t token) {
    AttachCondition(r.condition(), token);
  }
  /// `token` comes back from Wait() when `condition` (a read condition) triggers.
  void AttachCondition(dds_entity_t condition, dds_attach_t token) {
    Check(dds_waitset_attach(ws_.get(), condition, token), "dds_waitset_attach");
  }
  template <HilTopic T>
  void Detach(const Reader<T>& r) {
    Check(dds_waitset_detach(ws_.get(), r.condition()), "dds_waitset_detach");
  }

  /// Blocks until an attached reader has data, Wake() is called or the timeout passes. Returns
  /// the tokens of the triggered readers (empty on timeout; kWakeToken after Wake()).
  std::span<const dds_attach_t> Wait(std::chrono::nanoseconds timeout);
  /// Wait() until `deadline` (one already passed polls once).
  std::span<const dds_attach_t> WaitUntil(const time::Deadline& deadline) { return Wait(deadline.Left()); }
  /// Wakes a Wait() from another thread (e.g. for shutdown); safe from any thread.
  void Wake();

  static constexpr dds_attach_t kWakeToken = static_cast<dds_attach_t>(-1);

 private:
  Entity ws_;
  Entity guard_;
  std::array<dds_attach_t, kMaxBatch> triggered_{};
};

}  // namespace hil::dds
