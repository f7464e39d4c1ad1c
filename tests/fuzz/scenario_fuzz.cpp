// Fuzz target scenario: config/scenario.hpp's ParseScenario, the loader of every scenario file
// (`hil-rig run --scenario`, `hil-rig test`), on the input as the file's text, with the built-in
// parameters' default criteria.
//
// Invariants: a refusal is a one-line ConfigError naming the file (loader_checks.hpp); an
// accepted scenario has a name of 1..63 characters, a finite positive duration, finite initial
// state, mission steps in time order with finite times and (for a start) finite targets,
// uncertainties on winches 0..7 with finite values, and finite criteria.
#include <cmath>
#include <string>

#include "config/params_loader.hpp"
#include "config/scenario.hpp"
#include "tests/fuzz/loader_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const hil::config::Criteria kDefaults = hil::config::DefaultCriteria(hil::config::DefaultParams());
  const std::string text(reinterpret_cast<const char*>(data), size);
  hil::config::Scenario s;
  try {
    s = hil::config::ParseScenario(text, hil::fuzz::kSourceName, kDefaults);
  } catch (const hil::config::ConfigError& e) {
    hil::fuzz::CheckRefusal(e);
    return 0;
  }
  FUZZ_CHECK(!s.name.empty() && s.name.size() <= 63);
  FUZZ_CHECK(std::isfinite(s.duration_s) && s.duration_s > 0);
  FUZZ_CHECK(std::isfinite(s.initial_depth_m) && std::isfinite(s.initial_heel_deg) &&
             std::isfinite(s.initial_trim_deg));
  double last = -INFINITY;
  for (const hil::config::MissionStep& m : s.mission) {
    FUZZ_CHECK(std::isfinite(m.at_s) && m.at_s >= last);
    last = m.at_s;
    FUZZ_CHECK(std::isfinite(m.target_depth_m) && std::isfinite(m.speed_m_per_min));
  }
  for (const hil::config::WinchUncertainty& u : s.uncertainties) {
    FUZZ_CHECK(u.winch >= 0 && u.winch < 8);
    for (const double v : {u.lambda1.regular, u.lambda1.sudden, u.lambda1.offset, u.lambda2.regular, u.lambda2.sudden,
                           u.lambda2.offset, u.sudden_start_s, u.sudden_duration_s, u.offset_start_s})
      FUZZ_CHECK(std::isfinite(v));
  }
  const hil::config::Criteria& c = s.criteria;
  for (const double v : {c.final_depth_error_m, c.speed_error_avg_pct, c.heel_max_deg, c.trim_max_deg})
    FUZZ_CHECK(std::isfinite(v));
  FUZZ_CHECK(s.source == hil::fuzz::kSourceName);
  return 0;
}
