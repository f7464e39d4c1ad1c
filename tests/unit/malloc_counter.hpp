// Counts C heap allocations (malloc, calloc, realloc: Cyclone DDS's ddsrt_malloc and the C++
// operator new both end in them) made by one thread. Linked into a test (as an object
// library), it interposes those three functions on glibc's. Not available under
// AddressSanitizer, which interposes them itself: Available() is then false.
#pragma once

#include <cstdint>

namespace hil::test {

/// Counts the C heap allocations of the thread that constructed it, while it lives (one per
/// thread at a time).
class ThreadMallocCounter {
 public:
  /// Starts counting this thread's allocations from zero.
  ThreadMallocCounter();
  /// Stops counting.
  ~ThreadMallocCounter();
  ThreadMallocCounter(const ThreadMallocCounter&) = delete;
  ThreadMallocCounter& operator=(const ThreadMallocCounter&) = delete;
  /// Allocations counted so far.
  std::uint64_t count() const;
  /// False when the interposition is compiled out (sanitizer builds): count() stays 0.
  static bool Available();
};

}  // namespace hil::test
