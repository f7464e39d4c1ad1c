// Fuzz target params: config/params_loader.hpp's ParseParams, the strict loader every params.yaml
// a user gives (--params) goes through, on the input as the file's text (parsed by yaml-cpp
// through ParseYamlDocument, then bound key by key).
//
// Invariants: a refusal is a one-line ConfigError naming the file (loader_checks.hpp); an
// accepted file yields Params whose every member (ListParams, the loader's own binding table)
// is finite and inside the range the loader binds it with.
#include <string>

#include "config/params_loader.hpp"
#include "tests/fuzz/loader_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  hil::config::Params p;
  try {
    p = hil::config::ParseParams(text, hil::fuzz::kSourceName);
  } catch (const hil::config::ConfigError& e) {
    hil::fuzz::CheckRefusal(e);
    return 0;
  }
  for (const hil::config::ParamEntry& e : hil::config::ListParams(p)) FUZZ_CHECK(e.range.Contains(e.value));
  return 0;
}
