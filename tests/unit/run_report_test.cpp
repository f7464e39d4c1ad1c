// Unit tests of hil_run_report: WriteRunReport, WriteIndex, HtmlEscape, Base64Encode.
#include <gtest/gtest.h>

#include "tests/unit/env_override.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "rig/report/plot.hpp"
#include "rig/report/run_report.hpp"
#include "rig/report/time_series.hpp"

namespace hil::report {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kImg = "data:image/png;base64,";

// A fresh directory per test, removed afterwards unless HIL_KEEP_TEST_OUTPUT is set.
class Fixture : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::random_device rd;
    dir_ =
        fs::temp_directory_path() / ("hil_run_report_test_" + std::string(info->name()) + "_" + std::to_string(rd()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (std::getenv("HIL_KEEP_TEST_OUTPUT") != nullptr) {
      std::cout << "test output kept in " << dir_ << "\n";
      return;
    }
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir_;
};
class RunReport : public Fixture {};
class RunReportIndex : public Fixture {};

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t Count(const std::string& text, std::string_view what) {
  std::size_t n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

bool Contains(const std::string& text, std::string_view what) { return text.find(what) != std::string::npos; }

template <typename E, typename Fn>
void ExpectThrowContaining(Fn fn, const std::vector<std::string>& parts) {
  try {
    fn();
    ADD_FAILURE() << "no exception thrown";
  } catch (const E& e) {
    const std::string what = e.what();
    for (const auto& p : parts) {
      EXPECT_NE(what.find(p), std::string::npos) << "'" << p << "' not in message: " << what;
    }
  }
}

bool StartsWithPngSignature(const fs::path& png) {
  const std::string bytes = ReadAll(png);
  return bytes.size() > 8 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

// A synthetic run: 400 rows at 10 Hz, with every column of the series CSV.
std::vector<std::string> SeriesColumns() {
  std::vector<std::string> c = {"t_s", "depth_m", "planned_depth_m", "true_depth_m", "heel_deg", "trim_deg"};
  for (int i = 1; i <= 8; ++i) c.push_back("instr" + std::to_string(i) + "_m_per_min");
  for (int i = 1; i <= 8; ++i) c.push_back("speed" + std::to_string(i) + "_m_per_min");
  c.emplace_back("sync_error_tension_m_per_min");
  c.emplace_back("sync_error_mooring_m_per_min");
  for (int i = 1; i <= 8; ++i) c.push_back("valve" + std::to_string(i) + "_v");
  return c;
}

void WriteSeriesCsv(const fs::path& csv) {
  constexpr int kRows = 400;
  TimeSeries ts(SeriesColumns(), kRows);
  std::vector<double> row(ts.Columns().size());
  for (int i = 0; i < kRows; ++i) {
    const double t = 0.1 * i;
    const double planned = std::min(10.0, 0.5 * t);
    std::size_t k = 0;
    row[k++] = t;
    row[k++] = planned - 0.2 * (1 - std::exp(-t / 5));
    row[k++] = planned;
    row[k++] = planned - 0.15 * (1 - std::exp(-t / 5));
    row[k++] = 2.0 * std::sin(0.3 * t);
    row[k++] = 1.2 * std::cos(0.2 * t);
    for (int w = 0; w < 8; ++w) row[k++] = 3.0 * std::sin(0.1 * t + w);
    for (int w = 0; w < 8; ++w) row[k++] = 3.0 * std::sin(0.1 * t + w - 0.05);
    row[k++] = 0.1 * std::sin(t);
    row[k++] = 0.05 * std::cos(t);
    for (int w = 0; w < 8; ++w) row[k++] = 5.0 + std::sin(t + w);
    ts.Append(row);
  }
  WriteCsv(ts, csv);
}

RunReportInput SampleInput() {
  RunReportInput in;
  in.scenario_name = "Dive to 10 m";
  in.scenario_file = "scenarios/dive_10m.yaml";
  in.mode = "lockstep";
  in.passed = false;
  in.simulated_s = 40.0;
  in.wall_s = 8.0;
  in.criteria = {{"max_depth_error_m", 0.21, 0.5, true, true},
                 {"max_heel_deg", 2.0, 1.5, true, false},
                 {"settling_time_s", 0.0, 30.0, false, false}};
  in.nodes = {{"plant", "active", 10.0, 120.5, 480.0, 0, 4000, 4000, 0, true},
              {"controller", "active", 10.0, 80.0, 300.0, 2, 4000, 4000, 0, true},
              {"winch_ecu", "error", 10.0, 0.0, 0.0, 0, 100, 90, 3, false}};
  in.alarms = {{12.5, "plant", "warning", 0x2310, "heel beyond safety range", true},
               {20.0, "winch_ecu", "critical", 0x8130, "heartbeat lost", false}};
  in.rig_version = "0.1.0";
  in.rig_commit = "0123456789ab-dirty";
  in.date = "1999-12-31 23:59:59 UTC";
  in.host = "rig-host";
  in.seed = 7;
  in.commands = {{0.0, "start 10 m at 30 m/min", 30.0, 10.0}, {25.0, "hold", 0.0, 0.0}};
  in.limits = {0.5, 5.0, 3.0, 2.0, 1.5, 1.0};
  return in;
}

// ---------------------------------------------------------------------------------------------
// WriteRunReport

TEST_F(RunReport, WritesFiguresAndEveryRow) {
  // CI installs gnuplot; a missing gnuplot is a failure here, not a skip.
  ASSERT_TRUE(GnuplotAvailable()) << "gnuplot not found: install the Debian package gnuplot-nox";
  RunReportInput in = SampleInput();
  in.series_csv = dir_ / "series.csv";
  WriteSeriesCsv(in.series_csv);
  const fs::path out = dir_ / "out" / "run1";  // created, parents included
  const RunReportFiles files = WriteRunReport(in, out);

  EXPECT_EQ(files.html, out / "report.html");
  ASSERT_EQ(files.pngs.size(), 5u);
  for (const char* name : kReportFigures) {
    const fs::path png = out / name;
    EXPECT_NE(std::find(files.pngs.begin(), files.pngs.end(), png), files.pngs.end()) << name;
    ASSERT_TRUE(fs::exists(png)) << name;
    EXPECT_TRUE(StartsWithPngSignature(png)) << name;
  }
  // The attitude figure is drawn from a derived CSV holding the limits as constant columns.
  const std::string attitude = ReadAll(out / "attitude.csv");
  EXPECT_EQ(attitude.rfind("t_s,heel_deg,trim_deg,heel_safe_max_deg,heel_safe_min_deg,"
                           "heel_hard_max_deg,heel_hard_min_deg,trim_safe_max_deg,"
                           "trim_safe_min_deg,trim_hard_max_deg,trim_hard_min_deg\n",
                           0),
            0u);
  EXPECT_EQ(Count(attitude, ",1.5,-1.5,3,-3,1,-1,2,-2\n"), 400u);

  const std::string html = ReadAll(files.html);
  EXPECT_EQ(Count(html, kImg), 5u);
  // The embedded image is the PNG file's content.
  const std::string depth_b64 = Base64Encode(ReadAll(out / "depth.png"));
  EXPECT_TRUE(Contains(html, std::string(kImg) + depth_b64 + "\""));
  // Self-contained: nothing fetched from elsewhere.
  EXPECT_FALSE(Contains(html, "http:"));
  EXPECT_FALSE(Contains(html, "https:"));
  EXPECT_FALSE(Contains(html, "<link"));
  EXPECT_FALSE(Contains(html, "<script"));
  EXPECT_EQ(Count(html, "src=\""), Count(html, "src=\"data:image/png;base64,"));

  EXPECT_TRUE(Contains(html, "<title>Dive to 10 m</title>"));
  EXPECT_TRUE(Contains(html, "<h1>Dive to 10 m</h1>"));
  EXPECT_TRUE(Contains(html, "class=\"banner fail\">FAIL<"));
  EXPECT_TRUE(Contains(html, "lockstep"));
  EXPECT_TRUE(Contains(html, "scenarios/dive_10m.yaml"));
  EXPECT_TRUE(Contains(html, "40.000 s"));
  EXPECT_TRUE(Contains(html, "8.000 s"));
  EXPECT_TRUE(Contains(html, "<dd class=\"rtf\">5.00</dd>"));
  EXPECT_FALSE(Contains(html, "figure not drawn"));

  EXPECT_EQ(Count(html, "<tr class=\"criterion"), 3u);
  for (const auto& c : in.criteria) EXPECT_TRUE(Contains(html, "<td>" + c.name + "</td>"));
  EXPECT_TRUE(Contains(html, "<td class=\"ok\">PASS</td>"));
  EXPECT_TRUE(Contains(html, "<td class=\"bad\">FAIL</td>"));
  EXPECT_TRUE(Contains(html, "<td class=\"ne\">not evaluated</td>"));
  EXPECT_EQ(Count(html, "<tr class=\"node"), 3u);
  for (const auto& n : in.nodes) EXPECT_TRUE(Contains(html, "<td>" + n.name + "</td>"));
  EXPECT_EQ(Count(html, "<tr class=\"alarm\">"), 2u);
  for (const auto& a : in.alarms) EXPECT_TRUE(Contains(html, "<td>" + a.text + "</td>"));
  EXPECT_TRUE(Contains(html, "8976"));
  EXPECT_TRUE(Contains(html, "12.500"));
  // The header.
  for (const char* field :
       {"<dd class=\"version\">hil-rig 0.1.0</dd>", "<dd class=\"commit\">0123456789ab-dirty</dd>",
        "<dd class=\"date\">1999-12-31 23:59:59 UTC</dd>", "<dd class=\"host\">rig-host</dd>",
        "<dd class=\"scenario\">Dive to 10 m</dd>", "<dd class=\"seed\">7</dd>", "<dd class=\"mode\">lockstep</dd>"})
    EXPECT_TRUE(Contains(html, field)) << field;
}

// The figures' data (figures.csv): the planned depth, the errors and the limits. The synthetic
// run's planner moves at 30 m/min (0.5 m/s) until 20 s: its cruise, where the true depth, 0.15 m
// behind and closing, moves a little slower than commanded.
TEST_F(RunReport, FiguresCsvHasTheErrorsAndTheLimits) {
  ASSERT_TRUE(GnuplotAvailable()) << "gnuplot not found: install the Debian package gnuplot-nox";
  RunReportInput in = SampleInput();
  in.series_csv = dir_ / "series.csv";
  WriteSeriesCsv(in.series_csv);
  WriteRunReport(in, dir_ / "out");
  std::ifstream f(dir_ / "out" / "figures.csv");
  std::string header;
  ASSERT_TRUE(std::getline(f, header));
  EXPECT_EQ(header.rfind("t_s,planned_depth_m,depth_m,true_depth_m,depth_error_m,true_depth_error_m,target_error_m,"
                         "depth_limit_m,speed_error_pct,speed_error_mean_abs_pct,speed_limit_max_pct,"
                         "speed_limit_min_pct,instr1_m_per_min,speed1_m_per_min,speed_error1_m_per_min,",
                         0),
            0u)
      << header;
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(f, line);) {
    std::vector<std::string> fields;
    std::size_t b = 0;
    for (std::size_t e; (e = line.find(',', b)) != std::string::npos; b = e + 1)
      fields.push_back(line.substr(b, e - b));
    fields.push_back(line.substr(b));
    rows.push_back(fields);
  }
  ASSERT_EQ(rows.size(), 400u);
  // t = 5 s (row 50): planned 2.5 m, measured 0.2 (1 - e^-1) behind it.
  const std::vector<std::string>& r = rows[50];
  EXPECT_DOUBLE_EQ(std::stod(r[0]), 5.0);
  EXPECT_NEAR(std::stod(r[4]), -0.2 * (1 - std::exp(-1.0)), 1e-4);
  EXPECT_NEAR(std::stod(r[5]), -0.15 * (1 - std::exp(-1.0)), 1e-4);
  EXPECT_NEAR(std::stod(r[6]), 10.0 - (2.5 - 0.2 * (1 - std::exp(-1.0))), 1e-4) << "|measured - target|";
  EXPECT_EQ(r[7], "0.5");
  EXPECT_EQ(r[10], "5");
  EXPECT_EQ(r[11], "-5");
  // The true rate over 4.0..6.0 s against 30 m/min: 0.15 m/5 s e^-(t/5) slower, about -1.0 %.
  const double rate = (0.5 * 2.0 - 0.15 * (std::exp(-4.0 / 5) - std::exp(-6.0 / 5))) / 2.0 * 60.0;
  EXPECT_NEAR(std::stod(r[8]), 100.0 * (rate - 30.0) / 30.0, 0.01);
  EXPECT_FALSE(r[9].empty());
  // Within the first second (no full window) and after 20 s (at rest) there is no cruise.
  EXPECT_EQ(rows[5][8], "");
  EXPECT_EQ(rows[300][8], "");
  EXPECT_EQ(rows[300][9], rows[399][9]) << "the running mean stays when the cruise is over";
  // Winch 1: measured minus instructed.
  EXPECT_NEAR(std::stod(r[14]), std::stod(r[13]) - std::stod(r[12]), 1e-4);
}

// A limit that is not positive (not given) is no line: its constant columns are empty.
TEST_F(RunReport, ALimitNotGivenIsNotDrawn) {
  ASSERT_TRUE(GnuplotAvailable()) << "gnuplot not found: install the Debian package gnuplot-nox";
  RunReportInput in = SampleInput();
  in.limits = {};
  in.series_csv = dir_ / "series.csv";
  WriteSeriesCsv(in.series_csv);
  WriteRunReport(in, dir_ / "out");
  EXPECT_EQ(Count(ReadAll(dir_ / "out" / "attitude.csv"), ",,,,,,,,\n"), 400u);
  std::ifstream f(dir_ / "out" / "figures.csv");
  std::string line;
  std::getline(f, line);
  std::getline(f, line);
  // t, planned, measured, true, two depth errors, the target's distance, then the empty limit.
  std::size_t at = 0;
  for (int k = 0; k < 7; ++k) at = line.find(',', at) + 1;
  EXPECT_EQ(line[at], ',') << line;
}

// The leading rows whose planned depth reads 0 m while the measured depth does not (no plan
// yet) have it left out, so the planned depth has no segment from 0 m; the measured depth is
// kept.
TEST_F(RunReport, PlannedDepthBeforeTheFirstStatusIsLeftOut) {
  ASSERT_TRUE(GnuplotAvailable()) << "gnuplot not found: install the Debian package gnuplot-nox";
  RunReportInput in = SampleInput();
  in.commands = {{1.0, "start 20 m at 1.5 m/min", 1.5, 20.0}};
  in.series_csv = dir_ / "series.csv";
  std::ofstream csv(in.series_csv);
  for (std::size_t i = 0; i < SeriesColumns().size(); ++i) csv << (i ? "," : "") << SeriesColumns()[i];
  csv << "\n";
  for (int i = 0; i < 30; ++i) {
    const bool planned = i >= 3;
    csv << 0.1 * i << ",10.0," << (planned ? 10.0 : 0.0) << ",10.0";
    for (std::size_t k = 4; k < SeriesColumns().size(); ++k) csv << ",0";
    csv << "\n";
  }
  csv.close();
  WriteRunReport(in, dir_ / "out");
  std::ifstream f(dir_ / "out" / "figures.csv");
  std::string line;
  std::getline(f, line);
  for (int i = 0; i < 30; ++i) {
    ASSERT_TRUE(std::getline(f, line));
    const std::string expected = i >= 3 ? ",10,10,10," : ",,10,10,";
    EXPECT_EQ(line.find(expected), line.find(',')) << line;
  }
}

// The faults: a table, and each begin and end a dashed line on every figure (one mark for a
// fault too short to show two); a fault not seen has no mark.
TEST_F(RunReport, FaultsAreListedAndMarkedOnEveryFigure) {
  ASSERT_TRUE(GnuplotAvailable()) << "gnuplot not found: install the Debian package gnuplot-nox";
  RunReportInput in = SampleInput();
  in.series_csv = dir_ / "series.csv";
  WriteSeriesCsv(in.series_csv);
  ReportFault a, b, c;
  a = {0, "sensor_bias", "depth2", 10.0, 30.0};
  b = {1, "drive_reboot", "T4", 20.0, 20.1};
  c.index = 2;
  c.kind = "cable_snap";
  c.target = "M2";  // never seen: no mark
  in.faults = {a, b, c};
  const fs::path out = dir_ / "faults";
  const std::string html = ReadAll(WriteRunReport(in, out).html);
  EXPECT_EQ(Count(html, "<tr class=\"fault\">"), 3u);
  EXPECT_TRUE(Contains(html, "<td>drive_reboot</td><td>T4</td><td class=\"num\">20.000</td>"));
  EXPECT_TRUE(Contains(html, "<td>cable_snap</td><td>M2</td><td class=\"num\">-</td>"));
  for (const char* gp : {"depth.gp", "speed_error.gp", "attitude.gp", "winch_speeds.gp", "sync_errors.gp"}) {
    const std::string script = ReadAll(out / gp);
    EXPECT_EQ(Count(script, "set arrow "), 5u) << gp << ": two commands, three fault marks";
    EXPECT_TRUE(Contains(script, "'start 10 m at 30 m/min'")) << gp;
    EXPECT_TRUE(Contains(script, "'hold'")) << gp;
    EXPECT_TRUE(Contains(script, "'fault 0 sensor_bias depth2 ends'")) << gp;
    EXPECT_TRUE(Contains(script, "'fault 1 drive_reboot T4 (0.1 s)'")) << gp;
    EXPECT_FALSE(Contains(script, "cable_snap")) << gp;
  }
}

TEST_F(RunReport, PassBannerAndNoWallTime) {
  RunReportInput in = SampleInput();
  in.passed = true;
  in.wall_s = 0;
  in.alarms.clear();
  const std::string html = ReadAll(WriteRunReport(in, dir_).html);
  EXPECT_TRUE(Contains(html, "class=\"banner pass\">PASS<"));
  EXPECT_TRUE(Contains(html, "<dd class=\"rtf\">n/a</dd>"));
  EXPECT_TRUE(Contains(html, "No alarm was raised."));
}

TEST_F(RunReport, Base64KnownVectors) {
  EXPECT_EQ(Base64Encode(""), "");
  EXPECT_EQ(Base64Encode("M"), "TQ==");   // 1-byte tail
  EXPECT_EQ(Base64Encode("Ma"), "TWE=");  // 2-byte tail
  EXPECT_EQ(Base64Encode("Man"), "TWFu");
  // RFC 4648, section 10.
  EXPECT_EQ(Base64Encode("f"), "Zg==");
  EXPECT_EQ(Base64Encode("fo"), "Zm8=");
  EXPECT_EQ(Base64Encode("foo"), "Zm9v");
  EXPECT_EQ(Base64Encode("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64Encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64Encode("foobar"), "Zm9vYmFy");
  // Bytes >= 0x80 and NUL, and the last two alphabet characters.
  EXPECT_EQ(Base64Encode(std::string_view("\x00\xff\xfe", 3)), "AP/+");
  EXPECT_EQ(Base64Encode("\x89PNG\r\n\x1a\n"), "iVBORw0KGgo=");
}

// Decodes standard padded base64 (test-side reference for the round trip).
std::optional<std::string> Base64Decode(std::string_view s) {
  constexpr std::string_view kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  if (s.size() % 4 != 0) return std::nullopt;
  std::string out;
  for (std::size_t i = 0; i < s.size(); i += 4) {
    unsigned v = 0;
    int pad = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      const char c = s[i + k];
      unsigned d = 0;
      if (c == '=' && i + 4 == s.size() && k >= 2) {
        ++pad;
      } else {
        if (pad > 0) return std::nullopt;
        const auto pos = kAlphabet.find(c);
        if (pos == std::string_view::npos) return std::nullopt;
        d = static_cast<unsigned>(pos);
      }
      v = v << 6 | d;
    }
    out += static_cast<char>(v >> 16 & 0xff);
    if (pad < 2) out += static_cast<char>(v >> 8 & 0xff);
    if (pad < 1) out += static_cast<char>(v & 0xff);
  }
  return out;
}

TEST_F(RunReport, Base64RoundTrip) {
  std::string all;
  for (int b = 0; b < 256; ++b) all += static_cast<char>(b);
  std::mt19937 rng(42);
  for (std::size_t n = 0; n <= all.size(); ++n) {  // every length, so every tail
    std::string data = all.substr(0, n);
    std::shuffle(data.begin(), data.end(), rng);
    const std::string encoded = Base64Encode(data);
    ASSERT_EQ(encoded.size(), (n + 2) / 3 * 4) << n;
    EXPECT_EQ(Base64Decode(encoded), data) << n;
  }
}

TEST_F(RunReport, EscapesEveryInputString) {
  EXPECT_EQ(HtmlEscape(R"(<a href="x">&'</a>)"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;");
  EXPECT_EQ(HtmlEscape("plain µ°"), "plain µ°");

  const std::string evil = R"(<script>alert("x")</script> & 'y')";
  const std::string escaped = "&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt; &amp; &#39;y&#39;";
  RunReportInput in = SampleInput();
  in.scenario_name = "<b>dive</b> & \"co\"";
  in.scenario_file = "it's <here>.yaml";
  in.mode = "<i>mode</i>";
  in.criteria[0].name = "heel < 1.5 & trim > -1";
  in.nodes[0].name = "node \"a\" <1>";
  in.nodes[0].state = "<active>";
  in.alarms[0].text = evil;
  in.alarms[0].source = "<src>";
  in.alarms[0].severity = "<sev>";
  const std::string html = ReadAll(WriteRunReport(in, dir_).html);

  EXPECT_FALSE(Contains(html, evil));
  EXPECT_FALSE(Contains(html, "<script"));
  EXPECT_FALSE(Contains(html, "alert(\"x\")"));
  EXPECT_EQ(Count(html, escaped), 1u);
  for (const auto* raw : {"<b>", "<here>", "<i>", "heel < 1.5", "node \"a\"", "<1>", "<active>", "<src>", "<sev>"}) {
    EXPECT_FALSE(Contains(html, raw)) << raw;
  }
  EXPECT_TRUE(Contains(html, "<title>&lt;b&gt;dive&lt;/b&gt; &amp; &quot;co&quot;</title>"));
  EXPECT_TRUE(Contains(html, "<h1>&lt;b&gt;dive&lt;/b&gt; &amp; &quot;co&quot;</h1>"));
  EXPECT_TRUE(Contains(html, "it&#39;s &lt;here&gt;.yaml"));
  EXPECT_TRUE(Contains(html, "heel &lt; 1.5 &amp; trim &gt; -1"));
  EXPECT_TRUE(Contains(html, "node &quot;a&quot; &lt;1&gt;"));
}

TEST_F(RunReport, MissingSeriesWritesReportWithNote) {
  RunReportInput in = SampleInput();
  in.series_csv = dir_ / "no_such_series.csv";
  // Stale figures of an earlier run in the same directory are removed.
  std::ofstream(dir_ / "depth.png") << "old";
  const RunReportFiles files = WriteRunReport(in, dir_);
  EXPECT_TRUE(files.pngs.empty());
  for (const char* name : kReportFigures) {
    EXPECT_FALSE(fs::exists(dir_ / name)) << name;
  }
  const std::string html = ReadAll(files.html);
  EXPECT_EQ(Count(html, kImg), 0u);
  EXPECT_FALSE(Contains(html, "<img"));
  EXPECT_TRUE(Contains(html, "class=\"note series-missing\""));
  EXPECT_TRUE(Contains(html, "The time series is missing"));
  EXPECT_TRUE(Contains(html, HtmlEscape(in.series_csv.string())));
  EXPECT_EQ(Count(html, "figure not drawn"), 5u);
  // The rest of the report is there.
  EXPECT_EQ(Count(html, "<tr class=\"criterion"), 3u);
  EXPECT_EQ(Count(html, "<tr class=\"node"), 3u);
  EXPECT_EQ(Count(html, "<tr class=\"alarm\">"), 2u);

  in.series_csv.clear();  // no series given at all
  EXPECT_TRUE(Contains(ReadAll(WriteRunReport(in, dir_).html), "The time series is missing"));
}

using hil::test::EnvOverride;

TEST_F(RunReport, WithoutGnuplotWritesNoteInsteadOfFigures) {
  RunReportInput in = SampleInput();
  in.series_csv = dir_ / "series.csv";
  WriteSeriesCsv(in.series_csv);
  const fs::path out = dir_ / "out";
  RunReportFiles files;
  {
    EnvOverride path("PATH", (dir_ / "empty_bin").c_str());
    ASSERT_FALSE(GnuplotAvailable());
    files = WriteRunReport(in, out);
  }
  EXPECT_TRUE(files.pngs.empty());
  const std::string html = ReadAll(files.html);
  EXPECT_EQ(Count(html, kImg), 0u);
  EXPECT_EQ(Count(html, "figure not drawn"), 5u);
  EXPECT_EQ(Count(html, "gnuplot not found: install the Debian package gnuplot-nox"), 5u);
  EXPECT_FALSE(Contains(html, "series-missing"));
  EXPECT_FALSE(fs::exists(out / "depth.png"));
}

TEST_F(RunReport, UncreatableOutDirThrowsNamingIt) {
  std::ofstream(dir_ / "a_file") << "x";
  const fs::path out = dir_ / "a_file" / "run";
  ExpectThrowContaining<std::runtime_error>([&] { WriteRunReport(SampleInput(), out); }, {out.string()});
}

TEST_F(RunReport, UnreadableSeriesThrowsNamingIt) {
  RunReportInput in = SampleInput();
  in.series_csv = dir_ / "a_dir.csv";  // exists, but is not a file
  fs::create_directories(in.series_csv);
  ExpectThrowContaining<std::runtime_error>([&] { WriteRunReport(in, dir_ / "out"); }, {in.series_csv.string()});
  in.series_csv = dir_ / "empty.csv";
  std::ofstream(in.series_csv).close();
  ExpectThrowContaining<std::runtime_error>([&] { WriteRunReport(in, dir_ / "out"); },
                                            {in.series_csv.string(), "empty"});
}

TEST_F(RunReport, SeriesLackingAColumnThrowsNamingIt) {
  RunReportInput in = SampleInput();
  in.series_csv = dir_ / "short.csv";
  std::ofstream(in.series_csv) << "t_s,depth_m\n0,1\n";
  ExpectThrowContaining<std::runtime_error>([&] { WriteRunReport(in, dir_ / "out"); },
                                            {in.series_csv.string(), "heel_deg", "sync_error_mooring_m_per_min"});
}

// ---------------------------------------------------------------------------------------------
// WriteIndex

TEST_F(RunReportIndex, LinksCountsAndEscapes) {
  const fs::path index = dir_ / "site" / "index.html";
  const std::vector<IndexEntry> runs = {
      {"dive 10 m", true, "dive_10m/report.html", ""},
      {"<storm> & \"waves\"", false, "storm run/report.html", "max_heel_deg < limit"},
      {"mooring", true, dir_ / "site" / "runs" / "mooring" / "report.html", ""},
  };
  EXPECT_EQ(WriteIndex(runs, index, "Nightly <runs> & co"), index);
  const std::string html = ReadAll(index);

  EXPECT_TRUE(Contains(html, "<title>Nightly &lt;runs&gt; &amp; co</title>"));
  EXPECT_TRUE(Contains(html, "<span class=\"count\">2 of 3 runs passed</span>"));
  EXPECT_TRUE(Contains(html, "class=\"banner fail\""));
  EXPECT_EQ(Count(html, "<a href="), 3u);
  EXPECT_TRUE(Contains(html, "<a href=\"dive_10m/report.html\">dive 10 m</a>"));
  EXPECT_TRUE(Contains(html,
                       "<a href=\"storm%20run/report.html\">&lt;storm&gt; &amp; &quot;waves&quot;"
                       "</a>"));
  // An absolute report path is linked relative to the index.
  EXPECT_TRUE(Contains(html, "<a href=\"runs/mooring/report.html\">mooring</a>"));
  EXPECT_EQ(Count(html, ">PASS</td>"), 2u);
  EXPECT_EQ(Count(html, ">FAIL</td>"), 1u);
  EXPECT_TRUE(Contains(html, "<td>max_heel_deg &lt; limit</td>"));
  EXPECT_FALSE(Contains(html, "<storm>"));
  EXPECT_FALSE(Contains(html, "<runs>"));

  // All passed; no runs at all.
  WriteIndex({runs[0]}, index, "t");
  EXPECT_TRUE(Contains(ReadAll(index), "1 of 1 runs passed"));
  EXPECT_TRUE(Contains(ReadAll(index), "class=\"banner pass\""));
  WriteIndex({}, index, "t");
  EXPECT_TRUE(Contains(ReadAll(index), "0 of 0 runs passed"));
}

TEST_F(RunReportIndex, UnwritablePathThrowsNamingIt) {
  std::ofstream(dir_ / "a_file") << "x";
  const fs::path index = dir_ / "a_file" / "index.html";  // a file in place of the directory
  ExpectThrowContaining<std::runtime_error>([&] { WriteIndex({}, index, "t"); }, {index.string()});
  // A directory in place of the page.
  const fs::path dir_index = dir_ / "index.html";
  fs::create_directories(dir_index);
  ExpectThrowContaining<std::runtime_error>([&] { WriteIndex({}, dir_index, "t"); }, {dir_index.string()});
}

}  // namespace
}  // namespace hil::report
