// Fuzz target rig_config: rig/launch/rig_config.hpp's ParseRigConfig, the loader of the rig file
// (`hil-rig run --rig`), on the input as the file's text.
//
// Invariants: a refusal is a one-line ConfigError naming the file (loader_checks.hpp); an
// accepted file has the four roles, simulator first and in lockstep, each with a name of
// 1..63 characters and an executable unless external, CPUs in 0..1023, and its times inside
// the documented ranges (truth period 0.005..1 s, timeouts 0.1..3600 s).
#include <string>

#include "rig/launch/rig_config.hpp"
#include "tests/fuzz/loader_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  hil::rig::RigConfig c;
  try {
    c = hil::rig::ParseRigConfig(text, hil::fuzz::kSourceName);
  } catch (const hil::config::ConfigError& e) {
    hil::fuzz::CheckRefusal(e);
    return 0;
  }
  FUZZ_CHECK(c.roles.size() == 4 && c.roles[0].role == "simulator" && c.roles[0].lockstep);
  for (const hil::rig::RoleConfig& r : c.roles) {
    FUZZ_CHECK(!r.name.empty() && r.name.size() <= 63);
    FUZZ_CHECK(r.external || !r.exec.empty());
    for (const int cpu : r.lockstep_cpus) FUZZ_CHECK(cpu >= 0 && cpu <= 1023);
    FUZZ_CHECK(hil::rig::FindRole(c, r.role) != nullptr);
  }
  FUZZ_CHECK(c.truth_period_s >= 0.005 && c.truth_period_s <= 1.0);
  FUZZ_CHECK(c.ready_timeout_s >= 0.1 && c.ready_timeout_s <= 3600.0);
  FUZZ_CHECK(c.stop_timeout_s >= 0.1 && c.stop_timeout_s <= 3600.0);
  FUZZ_CHECK(c.can.kind == "udp" || c.can.kind == "uri");
  return 0;
}
