// The one configuration-error type of the rig: a bad parameter file, scenario, rig file or
// command-line option. It depends on nothing but the standard library, so every loader (params,
// scenario, rig, a node's options) throws it and every main catches it without depending on
// another loader. A main turns it into exit code 2 with what() on stderr.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace hil::config {

/// Value text a ConfigError carries for a key or section that is absent.
inline constexpr std::string_view kMissingValue = "<missing>";

/// How many characters of a key or value a message quotes before "...".
inline constexpr std::size_t kMaxValueChars = 80;

/// `s` with control characters escaped (\n, \r, \t; others and DEL as '?') so that a message
/// stays one line, cut to `max_chars` characters followed by "..." (npos: not cut).
inline std::string EscapeForMessage(std::string_view s, std::size_t max_chars = kMaxValueChars) {
  std::string out;
  for (const char c : s) {
    if (out.size() >= max_chars) {
      out += "...";
      break;
    }
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) {
      out += '?';
    } else {
      out += c;
    }
  }
  return out;
}

/// A configuration error. From a file: what() is
/// "<file>: key '<key>': value '<value>' <problem>; expected <expected>"; from a command line or
/// another source that has its own one-line message: that message.
class ConfigError : public std::runtime_error {
 public:
  /// Builds the one-line message from its parts (control characters escaped; key and value cut
  /// to 80 characters).
  ConfigError(std::string file, std::string key, std::string value, std::string problem, std::string expected)
      : std::runtime_error(Message(file, key, value, problem, expected)),
        file_(std::move(file)),
        key_(std::move(key)),
        value_(std::move(value)),
        problem_(std::move(problem)),
        expected_(std::move(expected)) {}
  /// An error whose one-line message names its option, value and expectation itself
  /// ("--can: 'x' is not a CAN URI; expected ..."); file() and key() are empty.
  explicit ConfigError(const std::string& message) : std::runtime_error(EscapeForMessage(message, npos())) {}

  /// The file (or source name) the error is in.
  const std::string& file() const noexcept { return file_; }
  /// Dotted key ("winch.inertia_kg_m2"), a section name, or "" for a whole-document error.
  const std::string& key() const noexcept { return key_; }
  /// The offending value as written, kMissingValue if absent, "" if there is none.
  const std::string& value() const noexcept { return value_; }
  /// What is wrong, e.g. "is out of range".
  const std::string& problem() const noexcept { return problem_; }
  /// What would have been accepted, e.g. "a number > 0".
  const std::string& expected() const noexcept { return expected_; }

 private:
  static constexpr std::size_t npos() { return std::string_view::npos; }
  static std::string Message(const std::string& file, const std::string& key, const std::string& value,
                             const std::string& problem, const std::string& expected) {
    // The problem may quote yaml-cpp's message, which shows a bad character raw: escaped too.
    return EscapeForMessage(file, npos()) + ": key '" + EscapeForMessage(key) + "': value '" + EscapeForMessage(value) +
           "' " + EscapeForMessage(problem, npos()) + "; expected " + EscapeForMessage(expected, npos());
  }
  std::string file_;
  std::string key_;
  std::string value_;
  std::string problem_;
  std::string expected_;
};

}  // namespace hil::config
