// Unit tests of rig/launch/junit: XML escaping and the JUnit report written to a file and read
// back.
#include "rig/launch/junit.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace hil::rig {
namespace {

std::filesystem::path TempFile(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(HIL_RIG_UNIT_TMP) / "junit";
  std::filesystem::create_directories(dir);
  const std::filesystem::path p = dir / name;
  std::filesystem::remove(p);
  return p;
}

std::string ReadAll(const std::filesystem::path& p) {
  std::ifstream f(p);
  EXPECT_TRUE(f.good()) << p;
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

TEST(XmlEscape, TheFiveSpecialCharacters) {
  EXPECT_EQ(XmlEscape("&"), "&amp;");
  EXPECT_EQ(XmlEscape("<"), "&lt;");
  EXPECT_EQ(XmlEscape(">"), "&gt;");
  EXPECT_EQ(XmlEscape("\""), "&quot;");
  EXPECT_EQ(XmlEscape("'"), "&apos;");
  EXPECT_EQ(XmlEscape("a<b && c>\"d\" 'e'"), "a&lt;b &amp;&amp; c&gt;&quot;d&quot; &apos;e&apos;");
  // Already escaped text is escaped again (no entity passes through).
  EXPECT_EQ(XmlEscape("&amp;"), "&amp;amp;");
}

TEST(XmlEscape, PlainTextAndUtf8PassThrough) {
  EXPECT_EQ(XmlEscape(""), "");
  EXPECT_EQ(XmlEscape("heel 3.2 deg > limit"), "heel 3.2 deg &gt; limit");
  EXPECT_EQ(XmlEscape("d\xc3\xa9j\xc3\xa0 \xe2\x89\xa4 5 %"), "d\xc3\xa9j\xc3\xa0 \xe2\x89\xa4 5 %");
  EXPECT_EQ(XmlEscape("~\x7f"), "~\x7f");
}

TEST(XmlEscape, ControlCharactersBecomeSpaces) {
  EXPECT_EQ(XmlEscape(std::string("a\x01"
                                  "b",
                                  3)),
            "a b");
  EXPECT_EQ(XmlEscape(std::string("\x00", 1)), " ");
  EXPECT_EQ(XmlEscape("x\x1fy\x1bz"), "x y z");
  EXPECT_EQ(XmlEscape("cr\rlf"), "cr lf");
  EXPECT_EQ(XmlEscape("\b\f\v"), "   ");
  // Newline and tab are legal XML characters and are kept (the header's "control characters
  // become spaces" excepts them).
  EXPECT_EQ(XmlEscape("a\nb\tc"), "a\nb\tc");
}

JUnitCase Passed(const std::string& name, double time_s) {
  JUnitCase c;
  c.name = name;
  c.time_s = time_s;
  return c;
}

JUnitCase With(JUnitResult r, const std::string& name, const std::string& message, double time_s = 0.0) {
  JUnitCase c = Passed(name, time_s);
  c.result = r;
  c.message = message;
  return c;
}

TEST(WriteJUnit, CountsTestsFailuresErrorsAndSkipped) {
  const auto file = TempFile("counts.xml");
  std::vector<JUnitSuite> suites(2);
  suites[0].name = "default";
  suites[0].time_s = 12.3456;
  suites[0].cases = {Passed("run", 12.0), Passed("final_depth_error_m", 0.0),
                     With(JUnitResult::kFailure, "heel_max_deg", "3.2 > 3")};
  suites[1].name = "fast";
  suites[1].time_s = 1.0;
  suites[1].cases = {With(JUnitResult::kError, "run", "exit code 1", 1.0),
                     With(JUnitResult::kSkipped, "speed_error_avg_pct", "expected failure")};
  WriteJUnit(file, suites);
  const std::string x = ReadAll(file);
  EXPECT_EQ(x.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", 0), 0u) << x;
  EXPECT_NE(x.find("<testsuites name=\"hil-rig\" tests=\"5\" failures=\"1\" errors=\"1\" skipped=\"1\" "
                   "time=\"13.346\">"),
            std::string::npos)
      << x;
  EXPECT_NE(x.find("<testsuite name=\"default\" id=\"0\" tests=\"3\" failures=\"1\" errors=\"0\" skipped=\"0\" "
                   "time=\"12.346\">"),
            std::string::npos)
      << x;
  EXPECT_NE(x.find("<testsuite name=\"fast\" id=\"1\" tests=\"2\" failures=\"0\" errors=\"1\" skipped=\"1\" "
                   "time=\"1.000\">"),
            std::string::npos)
      << x;
  EXPECT_EQ(Count(x, "<testsuite "), 2u);
  EXPECT_EQ(Count(x, "<testcase "), 5u);
  EXPECT_EQ(Count(x, "<failure "), 1u);
  EXPECT_EQ(Count(x, "<error "), 1u);
  EXPECT_EQ(Count(x, "<skipped "), 1u);
  EXPECT_NE(x.find("<testcase classname=\"default\" name=\"final_depth_error_m\" time=\"0.000\"/>"), std::string::npos)
      << x;
  EXPECT_NE(x.find("<error message=\"exit code 1\"/>"), std::string::npos) << x;
  EXPECT_EQ(Count(x, "</testsuite>"), 2u);
  EXPECT_EQ(x.substr(x.size() - std::string("</testsuites>\n").size()), "</testsuites>\n");
}

TEST(WriteJUnit, PropertiesTimestampHostnameOutputAndDetail) {
  std::vector<JUnitSuite> suites(1);
  JUnitSuite& s = suites[0];
  s.name = "default";
  s.timestamp = "1970-01-02T03:04:05";
  s.hostname = "bench-1";
  s.properties = {{"seed", "7"}, {"commit", "abc<def>"}};
  JUnitCase c = With(JUnitResult::kFailure, "heel_max_deg", "value 3.5 against limit 3");
  c.type = "criterion";
  c.detail = "heel at 612.3 s";
  c.system_out = "value 3.5, limit 3\n";
  s.cases = {c};
  s.system_out = "report: default/report.html\n";
  const std::string x = JUnitXml(suites);
  EXPECT_NE(x.find("timestamp=\"1970-01-02T03:04:05\" hostname=\"bench-1\">"), std::string::npos) << x;
  EXPECT_NE(x.find("<properties>\n      <property name=\"seed\" value=\"7\"/>\n      <property name=\"commit\" "
                   "value=\"abc&lt;def&gt;\"/>\n    </properties>"),
            std::string::npos)
      << x;
  EXPECT_NE(x.find("<failure message=\"value 3.5 against limit 3\" type=\"criterion\">heel at 612.3 s</failure>"),
            std::string::npos)
      << x;
  EXPECT_NE(x.find("<system-out>value 3.5, limit 3\n</system-out>\n    </testcase>"), std::string::npos) << x;
  EXPECT_NE(x.find("</testcase>\n    <system-out>report: default/report.html\n</system-out>\n  </testsuite>"),
            std::string::npos)
      << x;
  // The properties come before the cases, the suite's output after them (the format's order).
  EXPECT_LT(x.find("<properties>"), x.find("<testcase "));
}

TEST(WriteJUnit, FailureMessageAndNamesAreEscaped) {
  const auto file = TempFile("escaped.xml");
  std::vector<JUnitSuite> suites(1);
  suites[0].name = "a<b>&\"c\"";
  suites[0].cases = {With(JUnitResult::kFailure, "heel 'max'", "value 3.5 > 3 & <limit> \"deg\"\x01", 0.25)};
  WriteJUnit(file, suites);
  const std::string x = ReadAll(file);
  EXPECT_NE(x.find("<failure message=\"value 3.5 &gt; 3 &amp; &lt;limit&gt; &quot;deg&quot; \"/>"), std::string::npos)
      << x;
  EXPECT_NE(x.find("<testsuite name=\"a&lt;b&gt;&amp;&quot;c&quot;\" id=\"0\" tests=\"1\" failures=\"1\""),
            std::string::npos)
      << x;
  EXPECT_NE(x.find("classname=\"a&lt;b&gt;&amp;&quot;c&quot;\" name=\"heel &apos;max&apos;\" time=\"0.250\">"),
            std::string::npos)
      << x;
  EXPECT_EQ(x.find("<limit>"), std::string::npos) << x;
  EXPECT_EQ(x.find('\x01'), std::string::npos);
}

TEST(XmlEscape, BytesThatAreNotUtf8BecomeQuestionMarks) {
  // A log tail may hold any bytes: a stray continuation byte, a truncated sequence, an overlong
  // encoding, a surrogate, and U+FFFE are not XML characters; well-formed ones pass.
  EXPECT_EQ(XmlEscape("a\x80z"), "a?z");
  EXPECT_EQ(XmlEscape("\xc3"), "?");
  EXPECT_EQ(XmlEscape("\xe2\x89"), "??");
  EXPECT_EQ(XmlEscape("\xc0\xaf"), "??");
  EXPECT_EQ(XmlEscape("\xed\xa0\x80"), "???");
  EXPECT_EQ(XmlEscape("\xef\xbf\xbe"), "???");
  EXPECT_EQ(XmlEscape("\xf4\x90\x80\x80"), "????");
  EXPECT_EQ(XmlEscape("\xf0\x9f\x98\x80 ok"), "\xf0\x9f\x98\x80 ok");
  EXPECT_EQ(XmlEscape("\xff<"), "?&lt;");
}

TEST(WriteJUnit, NoSuitesIsAnEmptyReport) {
  const auto file = TempFile("empty.xml");
  WriteJUnit(file, {});
  const std::string x = ReadAll(file);
  EXPECT_NE(x.find("<testsuites name=\"hil-rig\" tests=\"0\" failures=\"0\" errors=\"0\" skipped=\"0\" "
                   "time=\"0.000\">\n</testsuites>\n"),
            std::string::npos)
      << x;
  EXPECT_EQ(Count(x, "<testsuite "), 0u);
}

TEST(WriteJUnit, RewritesAnExistingFile) {
  const auto file = TempFile("rewrite.xml");
  std::vector<JUnitSuite> suites(1);
  suites[0].name = "first";
  suites[0].cases = {Passed("run", 0.0)};
  WriteJUnit(file, suites);
  suites[0].name = "second";
  WriteJUnit(file, suites);
  const std::string x = ReadAll(file);
  EXPECT_EQ(x.find("first"), std::string::npos) << x;
  EXPECT_EQ(Count(x, "<?xml"), 1u);
  EXPECT_NE(x.find("second"), std::string::npos);
}

TEST(JUnitTimestamp, IsUtcWithoutAZone) {
  EXPECT_EQ(JUnitTimestamp(0), "1970-01-01T00:00:00");
  EXPECT_EQ(JUnitTimestamp(86400LL * 1000000000LL + 3723LL * 1000000000LL + 999999999LL), "1970-01-02T01:02:03");
}

}  // namespace
}  // namespace hil::rig
