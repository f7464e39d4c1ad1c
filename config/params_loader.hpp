// Strict YAML loader for config::Params (config/params.yaml) and a reusable strict-section reader.
//
// Strict means: every section and every key is required, unknown sections and keys are
// rejected, each key may appear once, and every value must be a plain (unquoted) finite number
// inside the range the binding table gives it. Every failure is a ConfigError whose what() is
// one line:
//
//   <file>: key '<section.key>': value '<value>' <problem>; expected <expectation>
//
// e.g. "params.yaml: key 'winch.inertia_kg_m2': value '-3' is out of range; expected a number > 0".
#pragma once

#include <deque>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "config/config_error.hpp"
#include "config/params.hpp"

namespace YAML {
class Node;
}  // namespace YAML

namespace hil::config {

/// The interval a numeric parameter must lie in; an infinite bound means "unbounded".
struct Range {
  double lo;       ///< lower bound
  double hi;       ///< upper bound
  bool lo_closed;  ///< lo itself is allowed
  bool hi_closed;  ///< hi itself is allowed

  /// (0, inf): strictly positive.
  static constexpr Range Positive() { return {0.0, kInf(), false, false}; }
  /// [0, inf): zero allowed (damping terms, noise levels, optional gains).
  static constexpr Range NonNegative() { return {0.0, kInf(), true, false}; }
  /// [lo, hi].
  static constexpr Range Closed(double lo, double hi) { return {lo, hi, true, true}; }
  /// (lo, hi].
  static constexpr Range OpenClosed(double lo, double hi) { return {lo, hi, false, true}; }

  /// True if v is finite and inside the interval.
  bool Contains(double v) const;
  /// Human-readable form for messages: "a number > 0", "a number in (0, 0.001]".
  std::string Describe() const;

 private:
  static constexpr double kInf() { return std::numeric_limits<double>::infinity(); }
};

/// Shortest text that reads back as exactly v ("0.001", "15000000", "1.9e-11"), for messages.
std::string FormatNumber(double v);

/// Strict reader of one YAML mapping whose values are named finite numbers.
class StrictSection {
 public:
  /// A section called `name`; messages name keys "<name>.<key>" (just "<key>" if name is "").
  explicit StrictSection(std::string name);

  /// Binds `key` to `*target` (which must outlive Read) with its allowed range; chainable.
  StrictSection& Bind(std::string key, double* target, Range range);

  /// The section's name.
  const std::string& name() const noexcept { return name_; }
  /// The bound keys, in binding order.
  std::vector<std::string> Keys() const;
  /// "<name>.<key>", or "<key>" for an unnamed section.
  std::string DottedKey(std::string_view key) const;

  /// Fills every bound target from `node` (a mapping; null counts as empty). Throws ConfigError
  /// on the first unknown/duplicate key or bad value in file order, then on the first missing
  /// key in binding order. Targets may be partly written when it throws.
  void Read(const YAML::Node& node, std::string_view source_name) const;

 private:
  struct Field {
    std::string key;
    double* target;
    Range range;
  };
  std::string name_;
  std::vector<Field> fields_;
};

/// Strict reader of a YAML document whose top level is a mapping of StrictSections.
class StrictDocument {
 public:
  /// Adds a required section; the reference stays valid for the document's lifetime.
  StrictSection& AddSection(std::string name);
  /// The section names, in the order they were added.
  std::vector<std::string> SectionNames() const;

  /// Parses `yaml_text` (see ParseYamlDocument) and reads it as Read(const YAML::Node&, ...).
  void Read(std::string_view yaml_text, std::string_view source_name) const;
  /// Reads every section from `root`; unknown or duplicate sections are rejected in file order,
  /// then missing ones in the order they were added.
  void Read(const YAML::Node& root, std::string_view source_name) const;

 private:
  std::deque<StrictSection> sections_;
};

/// Parses exactly one YAML document (empty text gives a null node); yaml-cpp errors become a
/// ConfigError with key '', the offending line as value and yaml-cpp's line/column message.
YAML::Node ParseYamlDocument(std::string_view yaml_text, std::string_view source_name);

/// A YAML value as an error message quotes it: kMissingValue when absent or null, a scalar as
/// written, a collection on one line in flow style (the scenario and rig files' loaders).
std::string YamlText(const YAML::Node& v);

/// True if `s` is valid UTF-8 with no control character (U+0000..U+001F, U+007F): text that
/// may be printed on a terminal and written into JSON and XML as it is (names, titles).
bool IsPrintableText(std::string_view s);

/// Reads a whole text file; ConfigError naming `path` if it cannot be opened or read, or is not
/// a regular file (a directory, a device).
std::string ReadTextFile(const std::string& path);

/// One parameter of Params as the loader binds it.
struct ParamEntry {
  std::string key;  ///< dotted key, "winch.inertia_kg_m2"
  double value;     ///< its value in the Params it was listed from
  Range range;      ///< the range ParseParams enforces
};

/// Every member of `p`, in params.yaml order, straight from the loader's binding table (which
/// is checked at compile time to cover every member of every sub-struct exactly once).
std::vector<ParamEntry> ListParams(const Params& p);

/// Parses a params.yaml text strictly; `source_name` is the file name used in ConfigError.
/// Besides the per-key ranges it checks that speed/sync/planner periods are integer multiples
/// of rates.plant_step_s and that winch.nominal_load_pressure_pa < winch.supply_pressure_pa.
Params ParseParams(std::string_view yaml_text, std::string_view source_name);

/// Reads and parses the file at `path` (which is the source name in errors).
Params LoadParams(const std::string& path);

/// The text of config/params.yaml as it was when the binary was built.
std::string_view DefaultParamsYaml();

/// ParseParams(DefaultParamsYaml(), "built-in params.yaml").
Params DefaultParams();

}  // namespace hil::config
