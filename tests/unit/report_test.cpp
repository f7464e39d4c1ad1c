// Unit tests of hil_report: TimeSeries + WriteCsv, RenderPng, ComparisonTable.
#include <gtest/gtest.h>

#include "tests/unit/env_override.hpp"

#include <array>
#include <atomic>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <new>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "rig/report/plot.hpp"
#include "rig/report/table.hpp"
#include "rig/report/time_series.hpp"

// ---------------------------------------------------------------------------------------------
// Counting allocations, to check that TimeSeries::Append does not allocate within its reserve.

namespace {
std::atomic<std::size_t> g_allocations{0};
}  // namespace

// GCC 12 pairs the inlined malloc/free with new/delete expressions and warns; the pairing is
// intended (both replaced together).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace hil::report {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards unless HIL_KEEP_TEST_OUTPUT is set.
class ReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::random_device rd;
    dir_ = fs::temp_directory_path() / ("hil_report_test_" + std::string(info->name()) + "_" + std::to_string(rd()));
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

std::vector<std::string> ReadLines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> Split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, sep)) out.push_back(field);
  if (!line.empty() && line.back() == sep) out.emplace_back();
  return out;
}

double ParseDouble(const std::string& s) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  EXPECT_EQ(ec, std::errc{}) << "cannot parse '" << s << "'";
  EXPECT_EQ(end, s.data() + s.size()) << "trailing characters in '" << s << "'";
  return v;
}

// Expects `fn` to throw E whose what() contains every one of `parts`.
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

// ---------------------------------------------------------------------------------------------
// TimeSeries

TEST(TimeSeries, AppendAndReadColumns) {
  TimeSeries ts({"t", "x", "y"}, 4);
  EXPECT_EQ(ts.Rows(), 0u);
  ts.Append(std::array{0.0, 1.0, 2.0});
  ts.Append(std::array{0.1, 1.5, 2.5});
  EXPECT_EQ(ts.Rows(), 2u);
  EXPECT_EQ(ts.Columns(), (std::vector<std::string>{"t", "x", "y"}));
  const auto x = ts.Column("x");
  ASSERT_EQ(x.size(), 2u);
  EXPECT_EQ(x[0], 1.0);
  EXPECT_EQ(x[1], 1.5);
  EXPECT_EQ(ts.ColumnIndex("y"), 2u);
  EXPECT_TRUE(ts.HasColumn("t"));
  EXPECT_FALSE(ts.HasColumn("z"));
}

TEST(TimeSeries, WrongRowWidthThrowsAndLeavesSeriesUnchanged) {
  TimeSeries ts({"t", "x"}, 4);
  EXPECT_THROW(ts.Append(std::array{1.0}), std::invalid_argument);
  EXPECT_THROW(ts.Append(std::array{1.0, 2.0, 3.0}), std::invalid_argument);
  EXPECT_THROW(ts.Append(std::span<const double>{}), std::invalid_argument);
  EXPECT_EQ(ts.Rows(), 0u);
  EXPECT_EQ(ts.Column("t").size(), 0u);
}

TEST(TimeSeries, UnknownColumnThrowsNamingIt) {
  TimeSeries ts({"t", "x"}, 1);
  ExpectThrowContaining<std::invalid_argument>([&] { (void)ts.Column("depth"); }, {"depth", "t, x"});
  EXPECT_THROW((void)ts.ColumnIndex("X"), std::invalid_argument);  // names are case-sensitive
}

TEST(TimeSeries, RejectsBadColumnNames) {
  EXPECT_THROW(TimeSeries({}, 1), std::invalid_argument);
  EXPECT_THROW(TimeSeries({"t", ""}, 1), std::invalid_argument);
  EXPECT_THROW(TimeSeries({"t", "a,b"}, 1), std::invalid_argument);
  EXPECT_THROW(TimeSeries({"t", "a\"b"}, 1), std::invalid_argument);
  EXPECT_THROW(TimeSeries({"t", "a\nb"}, 1), std::invalid_argument);
  EXPECT_THROW(TimeSeries({"t", "x", "t"}, 1), std::invalid_argument);
}

TEST(TimeSeries, AppendDoesNotAllocateWithinReserve) {
  constexpr std::size_t kRows = 1000;
  TimeSeries ts({"t", "a", "b", "c"}, kRows);
  const std::array row{1.0, 2.0, 3.0, 4.0};
  const std::size_t before = g_allocations.load();
  for (std::size_t i = 0; i < kRows; ++i) ts.Append(row);
  EXPECT_EQ(g_allocations.load(), before);
  EXPECT_EQ(ts.Rows(), kRows);
}

TEST(TimeSeries, GrowsPastReserve) {
  TimeSeries ts({"t", "x"}, 0);
  for (int i = 0; i < 100; ++i) {
    const double t = i;
    ts.Append(std::array{t, 2.0 * t});
  }
  ASSERT_EQ(ts.Rows(), 100u);
  for (std::size_t i = 0; i < 100; ++i) {
    EXPECT_EQ(ts.Column("t")[i], static_cast<double>(i));
    EXPECT_EQ(ts.Column("x")[i], 2.0 * static_cast<double>(i));
  }
}

// ---------------------------------------------------------------------------------------------
// WriteCsv

TEST_F(ReportTest, CsvHeaderAndExactRoundTrip) {
  const std::vector<double> values = {0.1,
                                      1e-12,
                                      12345.678901234,
                                      -0.0,
                                      1.0 / 3.0,
                                      -2.5e300,
                                      std::numeric_limits<double>::max(),
                                      std::numeric_limits<double>::denorm_min(),
                                      std::nextafter(1.0, 2.0),
                                      42.0};
  TimeSeries ts({"t", "value", "neg"}, values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    ts.Append(std::array{static_cast<double>(i) * 0.01, values[i], -values[i]});
  }
  const fs::path csv = dir_ / "series.csv";
  WriteCsv(ts, csv);

  const auto lines = ReadLines(csv);
  ASSERT_EQ(lines.size(), values.size() + 1);
  EXPECT_EQ(lines[0], "t,value,neg");
  for (std::size_t i = 0; i < values.size(); ++i) {
    const auto fields = Split(lines[i + 1], ',');
    ASSERT_EQ(fields.size(), 3u) << lines[i + 1];
    EXPECT_EQ(ParseDouble(fields[0]), static_cast<double>(i) * 0.01);
    const double v = ParseDouble(fields[1]);
    EXPECT_EQ(v, values[i]) << fields[1];
    EXPECT_EQ(std::signbit(v), std::signbit(values[i])) << fields[1];
    EXPECT_EQ(ParseDouble(fields[2]), -values[i]) << fields[2];
  }
  // Shortest round-trip form: no noise digits.
  EXPECT_EQ(Split(lines[1], ',')[1], "0.1");
  EXPECT_EQ(Split(lines[2], ',')[1], "1e-12");
  EXPECT_EQ(Split(lines[3], ',')[1], "12345.678901234");
}

TEST_F(ReportTest, CsvNonFiniteValues) {
  TimeSeries ts({"t", "x"}, 3);
  ts.Append(std::array{0.0, std::numeric_limits<double>::quiet_NaN()});
  ts.Append(std::array{1.0, std::numeric_limits<double>::infinity()});
  ts.Append(std::array{2.0, -std::numeric_limits<double>::infinity()});
  const fs::path csv = dir_ / "nonfinite.csv";
  WriteCsv(ts, csv);
  const auto lines = ReadLines(csv);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_TRUE(std::isnan(ParseDouble(Split(lines[1], ',')[1])));
  EXPECT_EQ(ParseDouble(Split(lines[2], ',')[1]), std::numeric_limits<double>::infinity());
  EXPECT_EQ(ParseDouble(Split(lines[3], ',')[1]), -std::numeric_limits<double>::infinity());
}

TEST_F(ReportTest, CsvDecimation) {
  TimeSeries ts({"i"}, 10);
  for (int i = 0; i < 10; ++i) ts.Append(std::array{static_cast<double>(i)});
  const fs::path csv = dir_ / "decimated.csv";
  WriteCsv(ts, csv, 3);
  EXPECT_EQ(ReadLines(csv), (std::vector<std::string>{"i", "0", "3", "6", "9"}));
  WriteCsv(ts, csv, 1);
  EXPECT_EQ(ReadLines(csv).size(), 11u);
  EXPECT_THROW(WriteCsv(ts, csv, 0), std::invalid_argument);
}

TEST_F(ReportTest, CsvEmptySeriesWritesHeaderOnly) {
  TimeSeries ts({"t", "x"}, 0);
  const fs::path csv = dir_ / "empty.csv";
  WriteCsv(ts, csv);
  EXPECT_EQ(ReadLines(csv), (std::vector<std::string>{"t,x"}));
}

TEST_F(ReportTest, UnwritableCsvPathThrowsNamingThePath) {
  TimeSeries ts({"t"}, 1);
  ts.Append(std::array{1.0});
  const fs::path bad = dir_ / "no_such_dir" / "out.csv";
  ExpectThrowContaining<std::runtime_error>([&] { WriteCsv(ts, bad); }, {bad.string()});
  // A directory in place of the file.
  ExpectThrowContaining<std::runtime_error>([&] { WriteCsv(ts, dir_); }, {dir_.string()});
}

// ---------------------------------------------------------------------------------------------
// RenderPng

// A two-panel figure of a depth step response, like the paper's Fig. 9.
void WriteDemoCsv(const fs::path& csv) {
  constexpr int kRows = 2001;
  TimeSeries ts({"t", "depth_ref", "depth", "e_depth", "u_1", "u_2"}, kRows);
  for (int i = 0; i < kRows; ++i) {
    const double t = 0.05 * i;
    const double ref = t < 10 ? 0.0 : 2.0 + 0.5 * std::sin(0.2 * (t - 10));
    const double lag = t < 10 ? 0.0 : 1.0 - std::exp(-(t - 10) / 3.0);
    const double depth = ref * lag;
    ts.Append(std::array{t, ref, depth, ref - depth, 4.0 * (ref - depth), 3.0 * (ref - depth) + 0.2 * std::sin(t)});
  }
  WriteCsv(ts, csv);
}

Figure DemoFigure() {
  Figure f;
  f.title = "Depth tracking, sinusoidal reference (regular uncertainties)";
  f.xcolumn = "t";
  f.xlabel = "time (s)";
  f.panels = {
      Panel{"depth (m)",
            {Curve{"depth_ref", "reference d_r", "lines lw 2 dt 2"}, Curve{"depth", "ARBFNN-BSMC", "lines lw 2"}}},
      Panel{"input (V)", {Curve{"u_1", "u_1", "lines lw 1.5"}, Curve{"u_2", "", ""}}},
  };
  return f;
}

bool StartsWithPngSignature(const fs::path& png) {
  std::ifstream in(png, std::ios::binary);
  std::array<char, 8> sig{};
  in.read(sig.data(), sig.size());
  const std::array<unsigned char, 8> expected{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (in.gcount() != 8) return false;
  for (std::size_t i = 0; i < 8; ++i) {
    if (static_cast<unsigned char>(sig[i]) != expected[i]) return false;
  }
  return true;
}

TEST_F(ReportTest, RenderPngWritesPng) {
  // CI installs gnuplot; a missing gnuplot is a failure here, not a skip.
  ASSERT_TRUE(GnuplotAvailable()) << "gnuplot not found: install the Debian package gnuplot-nox";
  const fs::path csv = dir_ / "fig.csv";
  const fs::path png = dir_ / "fig.png";
  WriteDemoCsv(csv);
  RenderPng(DemoFigure(), csv, png);
  ASSERT_TRUE(fs::exists(png));
  EXPECT_GT(fs::file_size(png), 1000u);
  EXPECT_TRUE(StartsWithPngSignature(png));
  EXPECT_TRUE(fs::exists(dir_ / "fig.gp"));
}

TEST_F(ReportTest, RenderPngQuotesLabelsAndPaths) {
  ASSERT_TRUE(GnuplotAvailable()) << "gnuplot not found: install the Debian package gnuplot-nox";
  const fs::path sub = dir_ / "it's a `dir` with spaces";
  fs::create_directories(sub);
  const fs::path csv = sub / "data.csv";
  const fs::path png = sub / "fig.png";
  WriteDemoCsv(csv);
  Figure f = DemoFigure();
  f.title = "quote ' backquote `false` backslash \\ dollar $1 at @x\nsecond line";
  f.panels[0].ylabel = "α (°)";
  RenderPng(f, csv, png);
  EXPECT_TRUE(StartsWithPngSignature(png));
}

TEST_F(ReportTest, RenderPngUnknownColumnIsAClearError) {
  // Checked against the CSV header before gnuplot runs, so no gnuplot needed here.
  const fs::path csv = dir_ / "fig.csv";
  WriteDemoCsv(csv);
  Figure f = DemoFigure();
  f.panels[1].curves.push_back(Curve{"pitch_rate", "q", "lines"});
  ExpectThrowContaining<std::runtime_error>([&] { RenderPng(f, csv, dir_ / "fig.png"); },
                                            {"pitch_rate", csv.string(), "t, depth_ref, depth"});
  EXPECT_FALSE(fs::exists(dir_ / "fig.png"));

  f = DemoFigure();
  f.xcolumn = "time";
  ExpectThrowContaining<std::runtime_error>([&] { RenderPng(f, csv, dir_ / "fig.png"); }, {"'time'"});
}

TEST_F(ReportTest, RenderPngMissingCsvNamesIt) {
  const fs::path csv = dir_ / "missing.csv";
  ExpectThrowContaining<std::runtime_error>([&] { RenderPng(DemoFigure(), csv, dir_ / "x.png"); }, {csv.string()});
}

TEST_F(ReportTest, RenderPngRejectsEmptyFigure) {
  const fs::path csv = dir_ / "fig.csv";
  WriteDemoCsv(csv);
  Figure f = DemoFigure();
  f.panels.clear();
  EXPECT_THROW(RenderPng(f, csv, dir_ / "x.png"), std::invalid_argument);
  f = DemoFigure();
  f.panels[0].curves.clear();
  EXPECT_THROW(RenderPng(f, csv, dir_ / "x.png"), std::invalid_argument);
  f = DemoFigure();
  f.panels[0].curves[0].style = "lines; system 'true'";
  EXPECT_THROW(RenderPng(f, csv, dir_ / "x.png"), std::invalid_argument);
}

// The legend sits right of the plot area, whose right margin grows with the longest entry; a
// curve out of the key has no entry; a mark has its own colour, and a colour that is not
// #rrggbb is refused before anything is written.
TEST_F(ReportTest, RenderPngPutsTheLegendRightOfTheDataAndColoursTheMarks) {
  ASSERT_TRUE(GnuplotAvailable()) << "gnuplot not found: install the Debian package gnuplot-nox";
  const fs::path csv = dir_ / "fig.csv";
  WriteDemoCsv(csv);
  const auto right_margin = [&](const Figure& f) {
    RenderPng(f, csv, dir_ / "fig.png");
    std::ifstream in(dir_ / "fig.gp");
    const std::string gp{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    EXPECT_NE(gp.find("set key at graph 1.02, graph 1 left top"), std::string::npos) << gp;
    const auto at = gp.find("margins ");
    EXPECT_NE(at, std::string::npos) << gp;
    double l = 0, r = 0;
    std::sscanf(gp.c_str() + at, "margins %lf,%lf", &l, &r);
    return std::pair{r, gp};
  };
  Figure f = DemoFigure();
  f.marks = {{1.0, "a command", "#006d2c"}, {2.0, "a fault", "#c00000"}};
  const auto [r_short, gp] = right_margin(f);
  EXPECT_NE(gp.find("lc rgb '#006d2c' dt 2"), std::string::npos) << gp;
  EXPECT_NE(gp.find("tc rgb '#c00000'"), std::string::npos) << gp;
  f.panels[1].curves[1].in_key = false;
  EXPECT_NE(right_margin(f).second.find("'u_2' with lines lw 2 notitle"), std::string::npos);
  f.panels[0].curves[0].label = "a much longer legend entry than the others";
  EXPECT_LT(right_margin(f).first, r_short) << "the plot area ends further left";

  f.marks[0].colour = "red";
  EXPECT_THROW(RenderPng(f, csv, dir_ / "x.png"), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
}

TEST_F(ReportTest, RenderPngReportsGnuplotErrors) {
  ASSERT_TRUE(GnuplotAvailable()) << "gnuplot not found: install the Debian package gnuplot-nox";
  const fs::path csv = dir_ / "fig.csv";
  WriteDemoCsv(csv);
  Figure f = DemoFigure();
  f.panels[0].curves[0].style = "no_such_style";
  ExpectThrowContaining<std::runtime_error>([&] { RenderPng(f, csv, dir_ / "bad.png"); },
                                            {"gnuplot exited with status", "no_such_style"});
  EXPECT_FALSE(fs::exists(dir_ / "bad.png"));
}

using hil::test::EnvOverride;

TEST_F(ReportTest, MissingGnuplotGivesInstallHint) {
  const fs::path csv = dir_ / "fig.csv";
  WriteDemoCsv(csv);
  EnvOverride path("PATH", (dir_ / "empty_bin").c_str());
  EXPECT_FALSE(GnuplotAvailable());
  ExpectThrowContaining<std::runtime_error>([&] { RenderPng(DemoFigure(), csv, dir_ / "fig.png"); },
                                            {"gnuplot not found: install the Debian package gnuplot-nox"});
}

// ---------------------------------------------------------------------------------------------
// ComparisonTable

std::vector<std::string> PrintedLines(const ComparisonTable& t) {
  std::ostringstream out;
  t.Print(out);
  std::vector<std::string> lines;
  std::istringstream in(out.str());
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

ComparisonTable PaperTable() {
  ComparisonTable t("Table 1: steady-state error, regular uncertainties",
                    {"curve", "parameter", "paper ABSMC", "ARBFNN-BSMC", "paper PID", "PID"});
  t.AddRow({"sinusoidal", "avg |e| (m/min)", 0.0097, 0.0041, 0.0451, 0.0300});
  t.AddRow({"step", "max |e| (m)", 0.12, 0.0833333, 1.5, 12.25});
  return t;
}

TEST(ComparisonTable, PrintsTitleHeaderRuleAndRows) {
  const auto lines = PrintedLines(PaperTable());
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0], "Table 1: steady-state error, regular uncertainties");
  EXPECT_EQ(lines[1].rfind("curve", 0), 0u);
  EXPECT_EQ(lines[2], std::string(lines[2].size(), '-'));
  EXPECT_EQ(lines[3].rfind("sinusoidal  avg |e| (m/min)", 0), 0u);
  EXPECT_NE(lines[3].find("0.0097"), std::string::npos);
  EXPECT_NE(lines[4].find("0.0833"), std::string::npos);
  EXPECT_NE(lines[4].find("12.2500"), std::string::npos);
  // Numbers are right-aligned: every numeric line ends with its last value.
  EXPECT_TRUE(lines[3].ends_with("0.0300"));
  EXPECT_TRUE(lines[1].ends_with("PID"));
}

TEST(ComparisonTable, EveryRowHasTheSameWidth) {
  const auto lines = PrintedLines(PaperTable());
  for (std::size_t i = 2; i < lines.size(); ++i) {
    EXPECT_EQ(DisplayWidth(lines[i]), DisplayWidth(lines[1])) << "line " << i << ": " << lines[i];
  }
}

TEST(ComparisonTable, LongCellWidensItsColumn) {
  ComparisonTable narrow = PaperTable();
  ComparisonTable wide = PaperTable();
  const std::string long_label = "a much longer parameter description µ±°";
  wide.AddRow({"step", long_label, 1.0, 2.0, 3.0, 4.0});
  const auto n = PrintedLines(narrow);
  const auto w = PrintedLines(wide);
  EXPECT_EQ(DisplayWidth(w[1]), DisplayWidth(n[1]) + DisplayWidth(long_label) - DisplayWidth("avg |e| (m/min)"));
  for (std::size_t i = 2; i < w.size(); ++i) EXPECT_EQ(DisplayWidth(w[i]), DisplayWidth(w[1]));
  // The columns after it moved right together: "paper ABSMC" starts after the long cell.
  const std::size_t header_col = w[1].find("paper ABSMC");
  EXPECT_EQ(header_col, w[1].find("curve") + 10 + 2 + DisplayWidth(long_label) + 2);
}

TEST(ComparisonTable, PerColumnPrecision) {
  ComparisonTable t("", {"name", "a", "b"});
  t.AddRow({"x", 1.23456789, 1.23456789});
  t.SetPrecision(1, 2);
  t.SetPrecision("b", 6);
  const auto lines = PrintedLines(t);
  ASSERT_EQ(lines.size(), 3u);  // no title line when the title is empty
  EXPECT_NE(lines[2].find("1.23 "), std::string::npos) << lines[2];
  EXPECT_TRUE(lines[2].ends_with("1.234568")) << lines[2];
  EXPECT_THROW(t.SetPrecision(3, 2), std::out_of_range);
  EXPECT_THROW(t.SetPrecision("c", 2), std::invalid_argument);
  EXPECT_THROW(t.SetPrecision(1, -1), std::invalid_argument);
}

TEST(ComparisonTable, WrongRowWidthThrows) {
  ComparisonTable t("t", {"a", "b"});
  EXPECT_THROW(t.AddRow({"x"}), std::invalid_argument);
  EXPECT_THROW(t.AddRow({"x", 1.0, 2.0}), std::invalid_argument);
  EXPECT_EQ(t.Rows(), 0u);
}

TEST(ComparisonTable, StringsInNumericColumns) {
  ComparisonTable t("t", {"curve", "paper", "measured"});
  t.AddRow({"step", "n/a", 0.5});
  t.AddRow({"sinusoidal", 0.0097, "—"});
  const auto lines = PrintedLines(t);
  for (std::size_t i = 2; i < lines.size(); ++i) {
    EXPECT_EQ(DisplayWidth(lines[i]), DisplayWidth(lines[1])) << lines[i];
  }
  EXPECT_TRUE(lines[4].ends_with("—"));  // right-aligned with the numbers
}

TEST(Format, FixedDecimals) {
  EXPECT_EQ(Format(0.0097, 4), "0.0097");
  EXPECT_EQ(Format(0.00974, 4), "0.0097");
  EXPECT_EQ(Format(0.00975001, 4), "0.0098");
  EXPECT_EQ(Format(12.25, 1), "12.2");  // round half to even on the binary value
  EXPECT_EQ(Format(3.0, 0), "3");
  EXPECT_EQ(Format(-1.5, 2), "-1.50");
  EXPECT_EQ(Format(-0.00001, 4), "0.0000");
  EXPECT_EQ(Format(-0.0, 2), "0.00");
  EXPECT_EQ(Format(std::numeric_limits<double>::quiet_NaN(), 3), "nan");
  EXPECT_EQ(Format(-std::numeric_limits<double>::infinity(), 3), "-inf");
  EXPECT_THROW(Format(1.0, -1), std::invalid_argument);
}

TEST(DisplayWidth, CountsCodePoints) {
  EXPECT_EQ(DisplayWidth(""), 0u);
  EXPECT_EQ(DisplayWidth("abc"), 3u);
  EXPECT_EQ(DisplayWidth("µ±°"), 3u);
}

}  // namespace
}  // namespace hil::report
