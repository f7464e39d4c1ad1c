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
/// Writes <testsuites> with every suite.
void WriteJUnit(const std::filesystem::path& file, const std::vector<JUnitSuite>& suites);

}  // namespace hil::rig
