// Helpers of the fuzz targets (tests/fuzz/*_fuzz.cpp): a reader that takes typed values off the
// front of a fuzz input (zeros once it is used up, so every input is a complete test case), and
// FUZZ_CHECK, which aborts on a broken invariant so that libFuzzer (or the replay test) reports
// the input. Compiles with clang for libFuzzer and with g++ for the replay tests.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>

#define FUZZ_CHECK(cond)                                                                \
  do {                                                                                  \
    if (!(cond)) {                                                                      \
      std::fprintf(stderr, "%s:%d: invariant broken: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                     \
    }                                                                                   \
  } while (0)

namespace hil::fuzz {

/// Reads little-endian integers, doubles and byte strings off the front of a fuzz input.
class Input {
 public:
  Input(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}

  bool empty() const { return at_ >= n_; }
  std::size_t left() const { return n_ - at_; }

  std::uint8_t U8() { return at_ < n_ ? p_[at_++] : 0; }
  template <typename T>
  T Int() {  // any integer type, its bytes taken as they come
    using U = std::make_unsigned_t<T>;
    U v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v = static_cast<U>(v | (static_cast<U>(U8()) << (8 * i)));
    return static_cast<T>(v);
  }
  bool Bool() { return (U8() & 1u) != 0; }
  /// One of the values that break numeric code (NaN, infinities, extremes, zeros) a quarter of
  /// the time, else any 64-bit pattern (which includes NaNs and denormals too).
  double Double() {
    const std::uint8_t sel = U8();
    if ((sel & 3u) == 0) {
      constexpr double kSpecial[] = {std::numeric_limits<double>::quiet_NaN(),
                                     -std::numeric_limits<double>::quiet_NaN(),
                                     std::numeric_limits<double>::infinity(),
                                     -std::numeric_limits<double>::infinity(),
                                     std::numeric_limits<double>::max(),
                                     std::numeric_limits<double>::lowest(),
                                     std::numeric_limits<double>::denorm_min(),
                                     0.0,
                                     -0.0,
                                     1.0,
                                     -1.0,
                                     1e-300,
                                     1e300,
                                     9.999999,
                                     10.0,
                                     10.000001};
      return kSpecial[(sel >> 2) % (sizeof kSpecial / sizeof kSpecial[0])];
    }
    if ((sel & 3u) == 1) return static_cast<double>(Int<std::int16_t>()) * 0.01;  // small, in range
    const std::uint64_t bits = Int<std::uint64_t>();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }
  /// Fills a fixed char array: a length byte, then that many bytes (no terminator added, so a
  /// full array is unterminated, as a corrupt sample may be).
  template <std::size_t N>
  void Chars(char (&out)[N]) {
    std::memset(out, 0, N);
    const std::size_t len = U8() % (N + 1);
    for (std::size_t i = 0; i < len; ++i) out[i] = static_cast<char>(U8());
  }
  /// The rest of the input as text.
  std::string_view Rest() {
    const std::string_view s(reinterpret_cast<const char*>(p_ + at_), n_ - at_);
    at_ = n_;
    return s;
  }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t at_ = 0;
};

}  // namespace hil::fuzz
