// What the loader fuzz targets (params, scenario, rig_config) check of a refusal: a loader
// refuses a file only with a ConfigError (any other exception escaping is a finding), whose
// what() names the file and is one line without raw control characters (config/params_loader.hpp:
// "Every failure is a ConfigError whose what() is one line"; key and value are escaped).
#pragma once

#include <string>
#include <string_view>

#include "config/params_loader.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace hil::fuzz {

inline constexpr const char* kSourceName = "fuzz.yaml";

inline void CheckRefusal(const config::ConfigError& e) {
  const std::string_view what = e.what();
  FUZZ_CHECK(what.substr(0, std::string_view(kSourceName).size()) == kSourceName);
  FUZZ_CHECK(e.file() == kSourceName);
  for (const char c : what) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) {
      std::fprintf(stderr, "refusal with a raw control character 0x%02X: ", static_cast<unsigned char>(c));
      for (const char d : what)
        std::fprintf(stderr, static_cast<unsigned char>(d) < 0x20 || d == 0x7F ? "\\x%02X" : "%c",
                     static_cast<unsigned char>(d));
      std::fprintf(stderr, "\n");
    }
    FUZZ_CHECK(static_cast<unsigned char>(c) >= 0x20 && c != 0x7F);
  }
}

}  // namespace hil::fuzz
