#include "interfaces/can/candump_log.hpp"

#include <cerrno>
#include <cstring>
#include <limits>

#include "interfaces/can/bus.hpp"

namespace hil::can {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";

int HexVal(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

std::size_t FormatCandumpLine(const CanFrame& f, std::string_view iface, char* buf, std::size_t size) {
  if (size < 64 + iface.size()) return 0;
  std::int64_t ns = f.stamp_ns;
  if (ns < 0) ns = 0;
  const long long sec = ns / 1000000000;
  const long usec = static_cast<long>((ns % 1000000000) / 1000);
  int n = std::snprintf(buf, size, "(%010lld.%06ld) %.*s ", sec, usec, static_cast<int>(iface.size()), iface.data());
  if (n < 0) return 0;
  std::size_t p = static_cast<std::size_t>(n);
  const std::uint32_t lid = ToLinuxId(f);
  const bool eff = (lid & (kLinuxEffFlag | kLinuxErrFlag)) != 0;
  const std::uint32_t idv = eff ? (lid & (kEffMask | kLinuxErrFlag)) : (lid & kSffMask);
  const int digits = eff ? 8 : 3;
  for (int i = digits - 1; i >= 0; --i) buf[p++] = kHex[(idv >> (4 * i)) & 0xF];
  buf[p++] = '#';
  const std::uint8_t dlc = f.dlc > 8 ? 8 : f.dlc;
  if ((f.id & kRtrFlag) && !f.error) {
    buf[p++] = 'R';
  } else {
    for (int i = 0; i < dlc; ++i) {
      buf[p++] = kHex[f.data[i] >> 4];
      buf[p++] = kHex[f.data[i] & 0xF];
    }
  }
  buf[p++] = '\n';
  buf[p] = '\0';
  return p;
}

bool ParseCandumpLine(std::string_view line, CanFrame& f, std::string* iface) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  f = CanFrame{};
  if (line.size() < 5 || line[0] != '(') return false;
  const auto close = line.find(')');
  if (close == std::string_view::npos) return false;
  const std::string_view ts = line.substr(1, close - 1);
  const auto dot = ts.find('.');
  if (dot == std::string_view::npos) return false;
  long long sec = 0, frac = 0;
  int frac_digits = 0;
  // The most seconds whose ns, plus any fraction, fit in the int64 stamp.
  constexpr long long kMaxSec = (std::numeric_limits<std::int64_t>::max() - 999999999) / 1000000000;
  for (std::size_t i = 0; i < dot; ++i) {
    if (ts[i] < '0' || ts[i] > '9') return false;
    sec = sec * 10 + (ts[i] - '0');
    if (sec > kMaxSec) return false;
  }
  for (std::size_t i = dot + 1; i < ts.size(); ++i) {
    if (ts[i] < '0' || ts[i] > '9' || frac_digits >= 9) return false;
    frac = frac * 10 + (ts[i] - '0');
    ++frac_digits;
  }
  while (frac_digits < 9) {
    frac *= 10;
    ++frac_digits;
  }
  f.stamp_ns = sec * 1000000000 + frac;
  std::string_view rest = line.substr(close + 1);
  if (rest.empty() || rest[0] != ' ') return false;
  rest.remove_prefix(1);
  const auto sp = rest.find(' ');
  if (sp == std::string_view::npos || sp == 0) return false;
  if (iface) iface->assign(rest.substr(0, sp));
  rest = rest.substr(sp + 1);
  const auto hash = rest.find('#');
  if (hash == std::string_view::npos || (hash != 3 && hash != 8)) return false;
  std::uint32_t id = 0;
  for (std::size_t i = 0; i < hash; ++i) {
    const int v = HexVal(rest[i]);
    if (v < 0) return false;
    id = (id << 4) | static_cast<std::uint32_t>(v);
  }
  std::string_view data = rest.substr(hash + 1);
  if (hash == 8 && !(id & kLinuxErrFlag)) id |= kLinuxEffFlag;
  FromLinuxId(id, f);
  if (!data.empty() && data[0] == 'R') {
    if (f.error) return false;
    f.id |= kRtrFlag;
    f.dlc = 0;
    if (data.size() == 2 && data[1] >= '0' && data[1] <= '8') f.dlc = static_cast<std::uint8_t>(data[1] - '0');
    return data.size() <= 2;
  }
  if (data.size() % 2 != 0 || data.size() > 16) return false;
  f.dlc = static_cast<std::uint8_t>(data.size() / 2);
  for (std::size_t i = 0; i < f.dlc; ++i) {
    const int hi = HexVal(data[2 * i]), lo = HexVal(data[2 * i + 1]);
    if (hi < 0 || lo < 0) return false;
    f.data[i] = static_cast<std::uint8_t>((hi << 4) | lo);
  }
  return true;
}

CandumpLogger::~CandumpLogger() { Close(); }

bool CandumpLogger::Open(const std::string& path, std::string& error) {
  Close();
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) {
    error = "cannot open CAN log \"" + path + "\" for writing: " + std::strerror(errno);
    return false;
  }
  // An own buffer: glibc ignores setvbuf's size without one (4 KiB, a write call every ~100
  // frames). 256 KiB is about 1.7 s of a default run's traffic.
  constexpr std::size_t kBufferBytes = 256 * 1024;
  if (!buffer_) buffer_ = std::make_unique<char[]>(kBufferBytes);
  std::setvbuf(file_, buffer_.get(), _IOFBF, kBufferBytes);
  lines_ = 0;
  path_ = path;
  error_.clear();
  return true;
}

bool CandumpLogger::Failed(int err) {
  if (error_.empty()) error_ = "cannot write CAN log \"" + path_ + "\": " + std::strerror(err);
  return false;
}

bool CandumpLogger::Write(const CanFrame& frame, std::string_view iface) {
  if (!file_) return false;
  char buf[160];
  if (iface.size() > 32) iface = iface.substr(0, 32);
  const std::size_t n = FormatCandumpLine(frame, iface, buf, sizeof buf);
  if (n == 0) return false;
  if (std::fwrite(buf, 1, n, file_) != n) return Failed(errno);
  ++lines_;
  return true;
}

bool CandumpLogger::Flush() {
  if (file_ && std::fflush(file_) != 0) return Failed(errno);
  return true;
}

bool CandumpLogger::Close() {
  if (!file_) return error_.empty();
  const bool flushed = std::fflush(file_) == 0;
  const int err = errno;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!flushed) return Failed(err);
  if (!closed) return Failed(errno);
  return error_.empty();
}

}  // namespace hil::can
