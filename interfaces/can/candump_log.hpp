// A CAN logger in candump's `-l` format, one frame a line:
//   (1700000000.123456) vcan0 123#DEADBEEF
//   (1700000000.123456) vcan0 12345678#0102      29-bit id: 8 hex digits
//   (1700000000.123456) vcan0 123#R              remote frame
//   (1700000000.123456) vcan0 20000040#0000000000000000   error frame (CAN_ERR_FLAG | class)
// Readable by candump/canplayer/log2asc and python-can's CanutilsLogReader.
#pragma once

#include <cstddef>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>

#include "interfaces/can/codec.hpp"

namespace hil::can {

/// Formats one line (with '\n') into buf; returns its length (0 if buf is too small, < 64).
std::size_t FormatCandumpLine(const CanFrame& frame, std::string_view iface, char* buf, std::size_t size);

/// Parses one line (without or with '\n'); false if malformed. iface receives the interface.
bool ParseCandumpLine(std::string_view line, CanFrame& frame, std::string* iface = nullptr);

class CandumpLogger {
 public:
  CandumpLogger() = default;
  ~CandumpLogger();
  CandumpLogger(const CandumpLogger&) = delete;
  CandumpLogger& operator=(const CandumpLogger&) = delete;

  /// Opens (truncates) the file; false with `error` set on failure.
  bool Open(const std::string& path, std::string& error);
  /// Writes one frame (no allocation); false if not open or the write failed (error()).
  bool Write(const CanFrame& frame, std::string_view iface);
  /// Flushes what is buffered; false if the write failed (error()).
  bool Flush();
  /// Flushes and closes; false if any write failed since Open (error()).
  bool Close();
  bool is_open() const { return file_ != nullptr; }
  std::size_t lines() const { return lines_; }
  /// The first write failure since Open, naming the file and the reason ("" if none).
  const std::string& error() const { return error_; }

 private:
  bool Failed(int err);  // keeps the first failure; false
  std::FILE* file_ = nullptr;
  std::string path_, error_;
  std::unique_ptr<char[]> buffer_;  ///< file_'s stdio buffer (outlives it; kept across Open)
  std::size_t lines_ = 0;
};

}  // namespace hil::can
