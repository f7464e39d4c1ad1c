// JUnit XML reports, in the format CI systems read (Ant's, as Jenkins documents it; the schema
// the tests check against is tests/system/junit.xsd): one testsuite per scenario, one testcase
// per pass criterion plus one for the run itself. Target hil_junit.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace hil::rig {

/// What became of one testcase.
enum class JUnitResult {
  kPassed,
  kFailure,  ///< a check failed (a criterion missed its limit)
  kError,    ///< the test could not be judged as written (a node died, a command was refused)
  kSkipped,  ///< not run, or a failure that was expected
};

/// One testcase: a criterion of a scenario, or the run itself.
struct JUnitCase {
  std::string name;
  JUnitResult result = JUnitResult::kPassed;
  std::string message;     ///< the failure's, error's or skip's one line (its `message`)
  std::string type;        ///< the failure's or error's kind (its `type`), e.g. "criterion"
  std::string detail;      ///< the failure's or error's text
  std::string system_out;  ///< the case's output: its measured value
  double time_s = 0.0;
};

/// One testsuite: a scenario's run.
struct JUnitSuite {
  std::string name;
  double time_s = 0.0;
  std::string timestamp;  ///< when it started, UTC, "YYYY-MM-DDTHH:MM:SS" (empty: left out)
  std::string hostname;   ///< where it ran (empty: left out)
  std::vector<std::pair<std::string, std::string>> properties;  ///< seed, mode, version, ...
  std::vector<JUnitCase> cases;
  std::string system_out;  ///< the suite's output: links, and the logs' tails on failure
};

/// Escapes &, <, >, " and ' for XML text and attributes. Characters XML 1.0 does not allow
/// (control characters other than newline and tab) become spaces, and bytes that are not UTF-8
/// become '?': a log tail of any bytes gives a well-formed document.
std::string XmlEscape(const std::string& s);
/// The <testsuites> document with every suite: counts of tests, failures, errors and skipped
/// cases on the document and on each suite.
std::string JUnitXml(const std::vector<JUnitSuite>& suites);
/// Writes JUnitXml(suites) to `file` whole or not at all; throws file::WriteError
/// (interfaces/file/write_file.hpp).
void WriteJUnit(const std::filesystem::path& file, const std::vector<JUnitSuite>& suites);

/// "YYYY-MM-DDTHH:MM:SS" of a Unix time in nanoseconds, UTC (JUnit's timestamp).
std::string JUnitTimestamp(long long unix_ns);

}  // namespace hil::rig
