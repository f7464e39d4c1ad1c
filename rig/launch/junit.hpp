// JUnit XML reports (the format CI systems read): one testsuite per scenario, one testcase per
// pass criterion plus one for the run itself.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace hil::rig {

struct JUnitCase {
  std::string name;
  std::string failure;  ///< empty: passed
  double time_s = 0.0;
};

struct JUnitSuite {
  std::string name;
  double time_s = 0.0;
  std::vector<JUnitCase> cases;
};

/// Escapes &, <, >, " and ' for XML text and attributes; control characters other than newline
/// and tab (which XML allows) become spaces.
std::string XmlEscape(const std::string& s);
/// The <testsuites> document with every suite.
std::string JUnitXml(const std::vector<JUnitSuite>& suites);
/// Writes JUnitXml(suites) to `file` whole or not at all; throws file::WriteError
/// (interfaces/file/write_file.hpp).
void WriteJUnit(const std::filesystem::path& file, const std::vector<JUnitSuite>& suites);

}  // namespace hil::rig
