#include "rig/monitor/verdict_channel.hpp"

#include <fcntl.h>
#include <limits.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "interfaces/dds/json.hpp"
#include "interfaces/dds/validate.hpp"

namespace hil::rig {

namespace {
using Json = nlohmann::json;
constexpr auto kReplace = Json::error_handler_t::replace;

}  // namespace

std::string EncodeVerdictReport(const VerdictReport& r) {
  Json j;
  j["verdict"] = r.verdict;
  j["foreign_verdicts"] = r.foreign_verdicts;
  j["output_errors"] = Json::array();
  for (std::size_t i = 0; i < r.output_errors.size() && i < kMaxOutputErrors; ++i)
    j["output_errors"].push_back(r.output_errors[i].substr(0, kMaxOutputErrorLength));
  std::string line = j.dump(-1, ' ', false, kReplace);
  // The verdict alone is about 1.5 KB; the errors are bounded above: drop them rather than
  // exceed an atomic pipe write.
  if (line.size() + 1 > PIPE_BUF) {
    j["output_errors"] = Json::array({"(output errors too long to report)"});
    line = j.dump(-1, ' ', false, kReplace);
  }
  line += '\n';
  return line;
}

std::optional<VerdictReport> DecodeVerdictReport(const std::string& line) {
  const Json j = Json::parse(line, nullptr, false);
  if (!j.is_object()) return std::nullopt;
  try {
    VerdictReport r;
    from_json(j.at("verdict"), r.verdict);
    if (!dds::Validate(r.verdict).ok()) return std::nullopt;
    r.foreign_verdicts = j.at("foreign_verdicts").get<std::uint64_t>();
    for (const Json& e : j.at("output_errors")) r.output_errors.push_back(e.get<std::string>());
    return r;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

VerdictChannelWriter::VerdictChannelWriter(int fd) : fd_(fd) {
  struct stat st {};
  if (fd < 0 || ::fstat(fd, &st) != 0 || !S_ISFIFO(st.st_mode))
    throw std::invalid_argument("--verdict-fd: value '" + std::to_string(fd) +
                                "' is not an open pipe; expected the descriptor hil-rig passes");
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) != 0)
    throw std::invalid_argument("--verdict-fd: cannot make descriptor " + std::to_string(fd) +
                                " non-blocking: " + std::strerror(errno));
  ::fcntl(fd, F_SETFD, FD_CLOEXEC);  // not into the monitor's own children
}

VerdictChannelWriter::~VerdictChannelWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void VerdictChannelWriter::Offer(const VerdictReport& r, std::chrono::nanoseconds wall_now) {
  pending_ = r;
  Poll(wall_now);
}

void VerdictChannelWriter::Poll(std::chrono::nanoseconds wall_now) {
  if (!pending_ || wall_now - last_sent_ < kVerdictSendInterval) return;
  if (TrySend()) last_sent_ = wall_now;
}

bool VerdictChannelWriter::TrySend() {
  if (!pending_) return true;
  const std::string line = EncodeVerdictReport(*pending_);
  const ssize_t n = ::write(fd_, line.data(), line.size());
  if (n == static_cast<ssize_t>(line.size())) {
    pending_.reset();
    ++sent_;
    return true;
  }
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return false;  // full: the next Poll retries
  ++errors_;  // EPIPE (hil-rig is gone) or worse: nothing more to send to
  pending_.reset();
  return false;
}

bool VerdictChannelWriter::Finish(std::chrono::nanoseconds timeout) {
  if (!pending_ || TrySend()) return true;
  if (!pending_) return false;  // the pipe is broken
  // Full: wait once for room (hil-rig drains the pipe while it stops the nodes).
  pollfd p{fd_, POLLOUT, 0};
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(timeout).count();
  if (::poll(&p, 1, static_cast<int>(std::max<std::int64_t>(ms, 0))) <= 0) return false;
  return TrySend();
}

VerdictChannelReader::VerdictChannelReader() {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("verdict channel: pipe: ") + std::strerror(errno));
  read_fd_ = fds[0];
  write_fd_ = fds[1];
  ::fcntl(read_fd_, F_SETFL, ::fcntl(read_fd_, F_GETFL) | O_NONBLOCK);
}

VerdictChannelReader::~VerdictChannelReader() {
  if (read_fd_ >= 0) ::close(read_fd_);
  CloseWriteEnd();
}

void VerdictChannelReader::CloseWriteEnd() {
  if (write_fd_ >= 0) ::close(write_fd_);
  write_fd_ = -1;
}

bool VerdictChannelReader::Poll() {
  bool fresh = false;
  char buf[PIPE_BUF];
  for (;;) {
    const ssize_t n = ::read(read_fd_, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    buffer_.append(buf, static_cast<std::size_t>(n));
    for (std::size_t nl; (nl = buffer_.find('\n')) != std::string::npos;) {
      if (auto r = DecodeVerdictReport(buffer_.substr(0, nl))) {
        latest_ = std::move(r);
        fresh = true;
      } else {
        ++malformed_;
      }
      buffer_.erase(0, nl + 1);
    }
    if (buffer_.size() > 4 * PIPE_BUF) {  // no line end in sight: not a report
      ++malformed_;
      buffer_.clear();
    }
  }
  return fresh;
}

}  // namespace hil::rig
