// Test helper: sets an environment variable for a scope and restores it on exit.
#pragma once

#include <cstdlib>
#include <optional>
#include <string>

namespace hil::test {

/// Sets `name` to `value` until destroyed, then restores the old value (or unsets it).
class EnvOverride {
 public:
  EnvOverride(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value, 1);
  }
  ~EnvOverride() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }
  EnvOverride(const EnvOverride&) = delete;
  EnvOverride& operator=(const EnvOverride&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

}  // namespace hil::test
