#include "rig/launch/junit.hpp"

#include <cstdio>
#include <sstream>

#include "interfaces/file/write_file.hpp"

namespace hil::rig {

std::string XmlEscape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      case '\'':
        o += "&apos;";
        break;
      default:
        o += (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') ? ' ' : c;
    }
  }
  return o;
}

std::string JUnitXml(const std::vector<JUnitSuite>& suites) {
  std::size_t tests = 0, failures = 0;
  for (const JUnitSuite& s : suites)
    for (const JUnitCase& c : s.cases) {
      ++tests;
      if (!c.failure.empty()) ++failures;
    }
  std::ostringstream f;
  char t[32];
  f << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  f << "<testsuites name=\"hil-rig\" tests=\"" << tests << "\" failures=\"" << failures << "\">\n";
  for (const JUnitSuite& s : suites) {
    std::size_t sf = 0;
    for (const JUnitCase& c : s.cases) sf += c.failure.empty() ? 0 : 1;
    std::snprintf(t, sizeof t, "%.3f", s.time_s);
    f << "  <testsuite name=\"" << XmlEscape(s.name) << "\" tests=\"" << s.cases.size() << "\" failures=\"" << sf
      << "\" time=\"" << t << "\">\n";
    for (const JUnitCase& c : s.cases) {
      std::snprintf(t, sizeof t, "%.3f", c.time_s);
      f << "    <testcase classname=\"" << XmlEscape(s.name) << "\" name=\"" << XmlEscape(c.name) << "\" time=\"" << t
        << "\"";
      if (c.failure.empty()) {
        f << "/>\n";
      } else {
        f << ">\n      <failure message=\"" << XmlEscape(c.failure) << "\"/>\n    </testcase>\n";
      }
    }
    f << "  </testsuite>\n";
  }
  f << "</testsuites>\n";
  return f.str();
}

void WriteJUnit(const std::filesystem::path& file, const std::vector<JUnitSuite>& suites) {
  file::WriteFileAtomically(file, JUnitXml(suites));
}

}  // namespace hil::rig
