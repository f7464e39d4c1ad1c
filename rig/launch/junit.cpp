#include "rig/launch/junit.hpp"

#include <cstdio>
#include <ctime>
#include <sstream>

#include "interfaces/file/write_file.hpp"

namespace hil::rig {
namespace {

/// The length of the well-formed UTF-8 sequence at s[i] (1..4), or 0 if there is none there
/// (a stray continuation byte, a truncated or overlong sequence, a surrogate, past U+10FFFF).
std::size_t Utf8Length(const std::string& s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  std::size_t n;
  char32_t cp;
  if ((c & 0xE0) == 0xC0) n = 2, cp = c & 0x1F;
  else if ((c & 0xF0) == 0xE0) n = 3, cp = c & 0x0F;
  else if ((c & 0xF8) == 0xF0) n = 4, cp = c & 0x07;
  else return 0;
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(i + k) & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (b(i + k) & 0x3F);
  }
  constexpr char32_t kLeast[] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < kLeast[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF) || cp == 0xFFFE || cp == 0xFFFF) return 0;
  return n;
}

const char* ResultElement(JUnitResult r) {
  switch (r) {
    case JUnitResult::kFailure:
      return "failure";
    case JUnitResult::kError:
      return "error";
    case JUnitResult::kSkipped:
      return "skipped";
    case JUnitResult::kPassed:
      break;
  }
  return "";
}

struct Counts {
  std::size_t tests = 0, failures = 0, errors = 0, skipped = 0;
  void Add(const JUnitCase& c) {
    ++tests;
    failures += c.result == JUnitResult::kFailure;
    errors += c.result == JUnitResult::kError;
    skipped += c.result == JUnitResult::kSkipped;
  }
};

std::string Seconds(double s) {
  char t[32];
  std::snprintf(t, sizeof t, "%.3f", s >= 0.0 ? s : 0.0);
  return t;
}

}  // namespace

std::string XmlEscape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const char c = s[i];
    const std::size_t n = Utf8Length(s, i);
    if (n == 0) {
      o += '?';
      ++i;
      continue;
    }
    if (n > 1) {
      o.append(s, i, n);
      i += n;
      continue;
    }
    ++i;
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
  Counts all;
  double time = 0.0;
  for (const JUnitSuite& s : suites) {
    for (const JUnitCase& c : s.cases) all.Add(c);
    time += s.time_s;
  }
  std::ostringstream f;
  f << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  f << "<testsuites name=\"hil-rig\" tests=\"" << all.tests << "\" failures=\"" << all.failures << "\" errors=\""
    << all.errors << "\" skipped=\"" << all.skipped << "\" time=\"" << Seconds(time) << "\">\n";
  for (std::size_t i = 0; i < suites.size(); ++i) {
    const JUnitSuite& s = suites[i];
    Counts n;
    for (const JUnitCase& c : s.cases) n.Add(c);
    f << "  <testsuite name=\"" << XmlEscape(s.name) << "\" id=\"" << i << "\" tests=\"" << n.tests << "\" failures=\""
      << n.failures << "\" errors=\"" << n.errors << "\" skipped=\"" << n.skipped << "\" time=\"" << Seconds(s.time_s)
      << "\"";
    if (!s.timestamp.empty()) f << " timestamp=\"" << XmlEscape(s.timestamp) << "\"";
    if (!s.hostname.empty()) f << " hostname=\"" << XmlEscape(s.hostname) << "\"";
    f << ">\n";
    if (!s.properties.empty()) {
      f << "    <properties>\n";
      for (const auto& [k, v] : s.properties)
        f << "      <property name=\"" << XmlEscape(k) << "\" value=\"" << XmlEscape(v) << "\"/>\n";
      f << "    </properties>\n";
    }
    for (const JUnitCase& c : s.cases) {
      f << "    <testcase classname=\"" << XmlEscape(s.name) << "\" name=\"" << XmlEscape(c.name) << "\" time=\""
        << Seconds(c.time_s) << "\"";
      if (c.result == JUnitResult::kPassed && c.system_out.empty()) {
        f << "/>\n";
        continue;
      }
      f << ">\n";
      if (c.result != JUnitResult::kPassed) {
        f << "      <" << ResultElement(c.result) << " message=\"" << XmlEscape(c.message) << "\"";
        if (c.result != JUnitResult::kSkipped && !c.type.empty()) f << " type=\"" << XmlEscape(c.type) << "\"";
        if (c.detail.empty() || c.result == JUnitResult::kSkipped) f << "/>\n";
        else f << ">" << XmlEscape(c.detail) << "</" << ResultElement(c.result) << ">\n";
      }
      if (!c.system_out.empty()) f << "      <system-out>" << XmlEscape(c.system_out) << "</system-out>\n";
      f << "    </testcase>\n";
    }
    if (!s.system_out.empty()) f << "    <system-out>" << XmlEscape(s.system_out) << "</system-out>\n";
    f << "  </testsuite>\n";
  }
  f << "</testsuites>\n";
  return f.str();
}

void WriteJUnit(const std::filesystem::path& file, const std::vector<JUnitSuite>& suites) {
  file::WriteFileAtomically(file, JUnitXml(suites));
}

std::string JUnitTimestamp(long long unix_ns) {
  const std::time_t t = static_cast<std::time_t>(unix_ns / 1000000000LL);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%S", &tm);
  return b;
}

}  // namespace hil::rig
