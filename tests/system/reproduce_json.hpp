// Reading `hil-rig reproduce --json` output in the acceptance tests.
#pragma once

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace hil::test {

using Json = nlohmann::json;

/// reproduce<n>.json from the folder named by HIL_REPRODUCE_DIR (set by ctest).
inline Json Load(int n = 1) {
  const char* dir = std::getenv("HIL_REPRODUCE_DIR");
  if (!dir) throw std::runtime_error("environment variable HIL_REPRODUCE_DIR not set");
  const std::string path = std::string(dir) + "/reproduce" + std::to_string(n) + ".json";
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read " + path);
  return Json::parse(f);
}

/// Tables 1-4 and Fig. 15 of one reading of Section IV's units: "cable_m_per_min" (the paper's
/// figures) or "motor_rad_s".
inline const Json& Variant(const Json& reproduce, const std::string& units) {
  return reproduce.at("variants").at(units);
}

/// The row of table1/table2 for a curve and controller.
inline const Json& Row(const Json& table, const std::string& curve, const std::string& controller) {
  for (const auto& r : table)
    if (r.at("curve") == curve && r.at("controller") == controller) return r;
  throw std::runtime_error("no row " + curve + "/" + controller);
}

/// The curves of Tables 1-2, in the paper's order.
inline constexpr const char* kCurves[] = {"sinusoidal", "ramp", "diving"};

}  // namespace hil::test
