// What a run leaves for people and for tools the project did not write (label system; fixture
// rig_report in tests/system/rig.cmake):
//  - CanLog: the can.log of a 3 s lockstep run (scenarios/can_log_short.yaml) is stamped with the
//    run's wall-clock start plus simulated time, in the `(sec.usec) iface id#data` form canplayer
//    takes, and Debian's log2asc (can-utils) converts it with its header once and one line per
//    frame.
//  - RunReport: the report of a 150 s lockstep run with a fault (scenarios/report_fault.yaml) names
//    the rig's version, commit, date, host, scenario, seed and mode, and has every figure; with
//    chromium on PATH a screenshot of the page is kept beside it (screenshot.png).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "interfaces/node/build_info.hpp"
#include "rig/report/run_report.hpp"

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

fs::path RunDir(const std::string& run) {
  const char* dir = std::getenv("HIL_RIG_RUNS");
  EXPECT_NE(dir, nullptr) << "HIL_RIG_RUNS is not set";
  return fs::path(dir ? dir : ".") / run;
}

std::string Slurp(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  EXPECT_TRUE(f.good()) << "no " << path;
  std::ostringstream o;
  o << f.rdbuf();
  return o.str();
}

Json Summary(const std::string& run) {
  const std::string text = Slurp(RunDir(run) / "summary.json");
  return Json::parse(text, nullptr, false);
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

// Runs `command` with /bin/sh; its stdout and exit status.
struct Output {
  std::string out;
  int status = -1;
};
Output Shell(const std::string& command) {
  Output o;
  std::FILE* p = ::popen(command.c_str(), "r");
  if (p == nullptr) return o;
  char buf[65536];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) o.out.append(buf, n);
  o.status = ::pclose(p);
  return o;
}

// A candump -l stamp "(sec.usec)" in microseconds; -1 if the line does not start with one.
std::int64_t StampUs(const std::string& line) {
  static const std::regex stamp(R"(^\((\d{10})\.(\d{6})\) )");
  std::smatch m;
  if (!std::regex_search(line, m, stamp)) return -1;
  return std::stoll(m[1]) * 1'000'000 + std::stoll(m[2]);
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// ---------------------------------------------------------------------------------------------
// can.log

TEST(CanLog, IsStampedWithTheRunsWallClockStartPlusSimulatedTimeInCanplayersFormat) {
  const Json j = Summary("can-log-short");
  ASSERT_TRUE(j.is_object());
  const std::int64_t start_us = j["wall"]["start_unix_ns"].get<std::int64_t>() / 1000;
  const std::vector<std::string> lines = Lines(Slurp(RunDir("can-log-short") / "can.log"));
  ASSERT_GT(lines.size(), 3u * 3000u) << "about 3200 frames a second";
  // (sec.usec) iface id#data: what canplayer -I reads (tests/vm/guest_rig.sh replays it).
  const std::regex frame(R"(^\(\d{10}\.\d{6}\) vcan0 ([0-9A-F]{3}|[0-9A-F]{8})#([0-9A-F]{2}){0,8}$)");
  const double duration_s = j["sim_time_s"].get<double>();
  std::int64_t last = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    ASSERT_TRUE(std::regex_match(lines[i], frame)) << "line " << i + 1 << ": " << lines[i];
    const std::int64_t t = StampUs(lines[i]);
    ASSERT_GE(t, last) << "line " << i + 1 << " goes back in time";
    last = t;
  }
  EXPECT_EQ(StampUs(lines.front()), start_us) << "the drives' boot-up at simulated time 0";
  EXPECT_LE(static_cast<double>(last - start_us) * 1e-6, duration_s) << lines.back();
  EXPECT_GE(static_cast<double>(last - start_us) * 1e-6, duration_s - 0.1) << lines.back();
}

// log2asc once printed its header for every frame of the first second: it takes a stamp of 0 s
// as "no frame yet".
TEST(CanLog, Log2ascConvertsItWithOneHeaderAndEveryFrame) {
  const fs::path log = RunDir("can-log-short") / "can.log";
  const std::size_t frames = Lines(Slurp(log)).size();
  ASSERT_GT(frames, 0u);
  const Output asc = Shell("TZ=UTC log2asc -I '" + log.string() + "' vcan0");
  ASSERT_EQ(asc.status, 0) << "log2asc (Debian package can-utils) failed";
  const std::vector<std::string> lines = Lines(asc.out);
  std::size_t dates = 0, bases = 0, rows = 0;
  const std::regex row(R"(^ *\d+\.\d{6} 1 +[0-9A-F]+x? +Rx +d \d( [0-9A-F]{2})*$)");
  for (const std::string& l : lines) {
    if (l.rfind("date ", 0) == 0) ++dates;
    else if (l.rfind("base hex", 0) == 0) ++bases;
    else if (std::regex_match(l, row)) ++rows;
  }
  EXPECT_EQ(dates, 1u) << asc.out.substr(0, 400);
  EXPECT_EQ(bases, 1u);
  EXPECT_EQ(rows, frames) << "one ASC line per frame of can.log";
  // The header's date is the first frame's, the run's start.
  const std::time_t first = static_cast<std::time_t>(StampUs(Lines(Slurp(log)).front()) / 1'000'000);
  std::tm tm{};
  ASSERT_NE(::gmtime_r(&first, &tm), nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%a %b %e %H:%M:%S %Y", &tm);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.front(), std::string("date ") + date);
}

// ---------------------------------------------------------------------------------------------
// report.html

constexpr const char* kReportRun = "report-fault";

TEST(RunReport, HeaderNamesVersionCommitDateHostScenarioSeedAndMode) {
  const std::string html = Slurp(RunDir(kReportRun) / "report.html");
  const Json j = Summary(kReportRun);
  ASSERT_TRUE(j.is_object());
  EXPECT_NE(html.find(std::string("<dd class=\"version\">hil-rig ") + hil::build::Version() + "</dd>"),
            std::string::npos);
  EXPECT_NE(html.find(std::string("<dd class=\"commit\">") + hil::build::Commit() + "</dd>"), std::string::npos);
  // The date is the run's wall-clock start (summary.json), in UTC.
  const std::time_t start = static_cast<std::time_t>(j["wall"]["start_unix_ns"].get<std::int64_t>() / 1'000'000'000);
  std::tm tm{};
  ASSERT_NE(::gmtime_r(&start, &tm), nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M:%S UTC", &tm);
  EXPECT_NE(html.find(std::string("<dd class=\"date\">") + date + "</dd>"), std::string::npos) << date;
  char host[256] = {};
  ASSERT_EQ(::gethostname(host, sizeof host - 1), 0);
  EXPECT_NE(html.find(std::string("<dd class=\"host\">") + host + "</dd>"), std::string::npos) << host;
  EXPECT_NE(html.find("<dd class=\"scenario\">report-fault</dd>"), std::string::npos);
  EXPECT_NE(html.find("<dd class=\"seed\">1</dd>"), std::string::npos);
  EXPECT_NE(html.find("<dd class=\"mode\">lockstep</dd>"), std::string::npos);
  EXPECT_TRUE(j["passed"].get<bool>()) << j["failing"].dump();
}

// A PNG's width and height (its IHDR chunk); 0, 0 if it is not a PNG.
std::pair<std::uint32_t, std::uint32_t> PngSize(const std::string& png) {
  if (png.size() < 24 || png.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0 || png.compare(12, 4, "IHDR") != 0) return {0, 0};
  const auto be = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 4; ++k) v = v << 8 | static_cast<unsigned char>(png[at + k]);
    return v;
  };
  return {be(16), be(20)};
}

TEST(RunReport, EveryFigureIsDrawnEmbeddedAndMarksTheCommandAndTheFault) {
  const fs::path dir = RunDir(kReportRun);
  const std::string html = Slurp(dir / "report.html");
  EXPECT_EQ(Count(html, "data:image/png;base64,"), std::size(hil::report::kReportFigures));
  for (const char* name : hil::report::kReportFigures) {
    const std::string png = Slurp(dir / name);
    const auto [w, h] = PngSize(png);
    EXPECT_GE(w, 800u) << name;
    EXPECT_GE(h, 250u) << name;
    // A figure with curves, a legend and labels compresses to tens of kB; an empty frame to a few.
    EXPECT_GT(png.size(), 20'000u) << name;
    std::string gp = dir / name;
    gp.replace(gp.size() - 3, 3, "gp");
    const std::string script = Slurp(gp);
    EXPECT_NE(script.find("'start 22 m at 1.5 m/min'"), std::string::npos) << gp;
    EXPECT_NE(script.find("'fault 0 sensor_noise depth2'"), std::string::npos) << gp;
    EXPECT_NE(script.find("'fault 0 sensor_noise depth2 ends'"), std::string::npos) << gp;
    EXPECT_NE(script.find("set key at graph 1.02, graph 1 left top"), std::string::npos)
        << gp << ": legend right of the data";
  }
  // The limits the verdict uses (Section II.E's, from params.yaml) and the safety range.
  EXPECT_NE(Slurp(dir / "depth.gp").find("'limit 0.5 m (at the end)'"), std::string::npos);
  EXPECT_NE(Slurp(dir / "speed_error.gp").find("'limit ±5 %'"), std::string::npos);
  const std::string attitude = Slurp(dir / "attitude.gp");
  for (const char* l : {"'safety range ±1.5°'", "'hard limit ±3°'", "'safety range ±1°'", "'hard limit ±2°'"})
    EXPECT_NE(attitude.find(l), std::string::npos) << l;
}

// The figures' data: no planned depth of 0 m before hil-master's first plan, and the
// speed error's running mean ends near the verdict's value.
TEST(RunReport, FiguresCsvHasNoSpuriousPlannedDepthAndTheVerdictsSpeedError) {
  const std::vector<std::string> lines = Lines(Slurp(RunDir(kReportRun) / "figures.csv"));
  ASSERT_GT(lines.size(), 800u);
  const auto split = [](const std::string& l) {
    std::vector<std::string> f;
    std::stringstream s(l);
    for (std::string x; std::getline(s, x, ',');) f.push_back(x);
    if (!l.empty() && l.back() == ',') f.emplace_back();
    return f;
  };
  const std::vector<std::string> header = split(lines[0]);
  const auto col = [&](const char* name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t planned = col("planned_depth_m"), truth = col("true_depth_m"),
                    mean = col("speed_error_mean_abs_pct"), err = col("speed_error_pct");
  std::size_t cruise = 0;
  std::string last_mean;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = split(lines[i]);
    ASSERT_EQ(f.size(), header.size()) << "line " << i + 1;
    if (!f[planned].empty()) {
      EXPECT_LT(std::abs(std::stod(f[planned]) - std::stod(f[truth])), 0.5) << "line " << i + 1 << ": " << lines[i];
    }
    if (!f[err].empty()) ++cruise;
    if (!f[mean].empty()) last_mean = f[mean];
  }
  EXPECT_GT(cruise, 100u) << "20 s of cruise at 10 rows a second";
  ASSERT_FALSE(last_mean.empty());
  const double verdict = Summary(kReportRun)["velocity_error_pct"]["avg"].get<double>();
  EXPECT_NEAR(std::stod(last_mean), verdict, 1.0) << "percentage points";
}

// A look at the page as a reader sees it: chromium's headless screenshot, kept in the run's
// folder (screenshot.png).
TEST(RunReport, ScreenshotOfThePage) {
  if (Shell("command -v chromium >/dev/null 2>&1").status != 0) GTEST_SKIP() << "chromium is not on PATH";
  const fs::path dir = RunDir(kReportRun), shot = dir / "screenshot.png";
  fs::remove(shot);
  const Output o = Shell(
      "chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1200,7600 "
      "--screenshot='" +
      shot.string() + "' 'file://" + fs::absolute(dir / "report.html").string() + "' 2>&1");
  ASSERT_EQ(o.status, 0) << o.out;
  const auto [w, h] = PngSize(Slurp(shot));
  EXPECT_EQ(w, 1200u);
  EXPECT_EQ(h, 7600u);
  std::printf("screenshot of the report: %s\n", shot.c_str());
}

}  // namespace
