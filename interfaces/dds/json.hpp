// The IDL types of idl/hil.idl as JSON (nlohmann-json), for recordings and the web panel.
// Field names are the IDL's; enums are their integer values (the IDL's declaration order);
// bounded strings are JSON strings. A JSON Schema of each type is derived from a sample of it,
// so the schema cannot disagree with what to_json writes.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "interfaces/dds/topics.hpp"

// nlohmann finds these by argument-dependent lookup: the generated C types live in the global
// namespace, so the functions do too.
void to_json(nlohmann::json& j, const hil_SensorReadings& s);
void to_json(nlohmann::json& j, const hil_GroundTruth& s);
void to_json(nlohmann::json& j, const hil_WinchSpeedInstructions& s);
void to_json(nlohmann::json& j, const hil_WinchStates& s);
void to_json(nlohmann::json& j, const hil_MissionCommand& s);
void to_json(nlohmann::json& j, const hil_MissionAck& s);
void to_json(nlohmann::json& j, const hil_MissionStatus& s);
void to_json(nlohmann::json& j, const hil_Alarm& s);
void to_json(nlohmann::json& j, const hil_NodeHealth& s);
void to_json(nlohmann::json& j, const hil_Verdict& s);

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
