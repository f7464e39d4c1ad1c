#include "tests/unit/malloc_counter.hpp"

#include <cstddef>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define HIL_MALLOC_COUNTER 0
#else
#define HIL_MALLOC_COUNTER 1
#endif

namespace {
// Initial-exec TLS of the executable: reading it allocates nothing, even inside malloc.
thread_local bool t_counting = false;
thread_local std::uint64_t t_count = 0;
}  // namespace

#if HIL_MALLOC_COUNTER
extern "C" {
// glibc's own entry points, which its malloc, calloc and realloc are aliases of.
void* __libc_malloc(std::size_t n);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t n);

void* malloc(std::size_t n) {
  if (t_counting) ++t_count;
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  if (t_counting) ++t_count;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  if (t_counting) ++t_count;
  return __libc_realloc(p, n);
}
}  // extern "C"
#endif

namespace hil::test {

ThreadMallocCounter::ThreadMallocCounter() {
  t_count = 0;
  t_counting = true;
}
ThreadMallocCounter::~ThreadMallocCounter() { t_counting = false; }
std::uint64_t ThreadMallocCounter::count() const { return t_count; }
bool ThreadMallocCounter::Available() { return HIL_MALLOC_COUNTER != 0; }

}  // namespace hil::test
