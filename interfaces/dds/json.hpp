// The IDL types of idl/hil.idl as JSON (nlohmann-json), for recordings and the web panel, and
// back (hil-rig replay). Field names are the IDL's; enums are their integer values (the IDL's
// declaration order); bounded strings are JSON strings. A JSON Schema of each type is derived
// from a sample of it, so the schema cannot disagree with what to_json writes.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "interfaces/dds/topics.hpp"

// nlohmann finds these by argument-dependent lookup: the generated C types live in the global
// namespace, so the functions do too.
// to_json refreshes `j` in place when it already holds a document of the same type (a recorder
// keeps one per topic): existing members are found without building a key, numbers, arrays of
// the same length and strings within their capacity reuse their nodes, so a stream of samples
// is converted without heap allocation. `j` must be null (as in `json j = sample`) or hold the
// same type's document; the result is the same as from a null `j`.
void to_json(nlohmann::json& j, const hil_SensorReadings& s);
void to_json(nlohmann::json& j, const hil_GroundTruth& s);
void to_json(nlohmann::json& j, const hil_WinchSpeedInstructions& s);
void to_json(nlohmann::json& j, const hil_WinchStates& s);
void to_json(nlohmann::json& j, const hil_MissionCommand& s);
void to_json(nlohmann::json& j, const hil_MissionAck& s);
void to_json(nlohmann::json& j, const hil_MissionStatus& s);
void to_json(nlohmann::json& j, const hil_Alarm& s);
void to_json(nlohmann::json& j, const hil_FaultEvent& s);
void to_json(nlohmann::json& j, const hil_NodeHealth& s);
void to_json(nlohmann::json& j, const hil_CanBusLoad& s);
void to_json(nlohmann::json& j, const hil_Verdict& s);

// The inverse of to_json: every field must be present (extra keys are ignored), except
// NodeHealth.input_ports, which recordings made before the input accounting lack (no ports).
// - Numbers: a double accepts any JSON number, and null as NaN (to_json writes a non-finite
//   value as null); an integer field accepts only a JSON integer within its type's range.
// - Booleans must be JSON booleans; enums integers in the IDL's range (Cyclone would refuse to
//   write any other value).
// - Arrays of the IDL must have their exact length. Verdict.criteria holds 0..8 entries and
//   sets criteria_count (a single all-empty entry, which to_json writes for a verdict with no
//   criteria, reads back as criteria_count 0); the entries after it are zeroed.
// - Bounded strings are copied up to their bound (longer text is cut) and always terminated;
//   the bytes after the terminator are zeroed.
// A bad value throws std::invalid_argument naming the type and field, e.g.
// "hil::GroundTruth.cable_tension_n: expected an array of 8 numbers, got 7 items".
void from_json(const nlohmann::json& j, hil_SensorReadings& s);
void from_json(const nlohmann::json& j, hil_GroundTruth& s);
void from_json(const nlohmann::json& j, hil_WinchSpeedInstructions& s);
void from_json(const nlohmann::json& j, hil_WinchStates& s);
void from_json(const nlohmann::json& j, hil_MissionCommand& s);
void from_json(const nlohmann::json& j, hil_MissionAck& s);
void from_json(const nlohmann::json& j, hil_MissionStatus& s);
void from_json(const nlohmann::json& j, hil_Alarm& s);
void from_json(const nlohmann::json& j, hil_FaultEvent& s);
void from_json(const nlohmann::json& j, hil_NodeHealth& s);
void from_json(const nlohmann::json& j, hil_CanBusLoad& s);
void from_json(const nlohmann::json& j, hil_Verdict& s);

namespace hil::dds {

/// A JSON Schema (draft 2020-12) of the JSON value `sample`: objects with their properties,
/// arrays with the schema of their first item, integers, numbers, booleans and strings.
/// `title` names the type (e.g. "hil::GroundTruth").
nlohmann::json SchemaOf(const nlohmann::json& sample, const std::string& title);

/// The JSON Schema of IDL type T, derived from a value-initialised T.
template <typename T>
nlohmann::json SchemaOf(const std::string& title) {
  const T zero{};
  return SchemaOf(nlohmann::json(zero), title);
}

}  // namespace hil::dds
