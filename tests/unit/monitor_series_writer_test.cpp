// Unit tests of rig/monitor/series_writer: the run report's CSV series, rows matched by time in
// lockstep, the latest values in real time, rows without their own samples counted, and a file
// that cannot be opened or written named in the error.
#include "rig/monitor/series_writer.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace hil::rig {
namespace {

constexpr std::int64_t kStep = 5'000'000;  // 200 Hz

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("monitor_series_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(f, l);) out.push_back(l);
  return out;
}

hil_GroundTruth Truth(std::int64_t t, double depth) {
  hil_GroundTruth g{};
  g.sample_time_ns = t;
  g.depth_m = depth;
  g.heel_rad = 3.14159265358979323846 / 180.0;  // 1 deg
  return g;
}

hil_MissionStatus Status(double depth) {
  hil_MissionStatus s{};
  s.depth_m = depth;
  s.planned_depth_m = depth + 0.5;
  return s;
}

hil_WinchSpeedInstructions Instr(std::int64_t t, double v) {
  hil_WinchSpeedInstructions i{};
  i.sample_time_ns = t;
  i.publish_time_ns = t + 1;
  for (double& s : i.speed_m_per_min) s = v;
  return i;
}

hil_WinchStates States(std::int64_t t, double v) {
  hil_WinchStates s{};
  s.sample_time_ns = t;
  s.publish_time_ns = t + 1;
  for (int k = 0; k < 8; ++k) s.speed_m_per_min[k] = v + k * 0.01;
  for (double& u : s.valve_v) u = 0.25;
  return s;
}

// The instruction column (first) and the first measured speed column of a row.
std::string Column(const std::string& row, int index) {
  std::stringstream ss(row);
  std::string cell;
  for (int i = 0; i <= index && std::getline(ss, cell, ','); ++i) {
  }
  return cell;
}
constexpr int kInstr1 = 6, kSpeed1 = 14;

class SeriesWriterTest : public ::testing::Test {
 protected:
  void TearDown() override { std::filesystem::remove(path_); }
  std::string path_ = TempPath(::testing::UnitTest::GetInstance()->current_test_info()->name());
};

TEST_F(SeriesWriterTest, TheHeaderNamesEveryColumn) {
  {
    SeriesWriter w(path_, kStep, true);
    ASSERT_FALSE(w.Close());
  }
  const auto lines = Lines(path_);
  ASSERT_EQ(lines.size(), 1u);
  std::string expected = "t_s,depth_m,planned_depth_m,true_depth_m,heel_deg,trim_deg";
  for (int i = 1; i <= 8; ++i) expected += ",instr" + std::to_string(i) + "_m_per_min";
  for (int i = 1; i <= 8; ++i) expected += ",speed" + std::to_string(i) + "_m_per_min";
  expected += ",sync_error_tension_m_per_min,sync_error_mooring_m_per_min";
  for (int i = 1; i <= 8; ++i) expected += ",valve" + std::to_string(i) + "_v";
  EXPECT_EQ(lines[0], expected);
}

TEST_F(SeriesWriterTest, ARowHasTheDocumentedFormat) {
  SeriesWriter w(path_, kStep, false);
  w.TakeInstructions(Instr(0, 1.5));
  w.TakeStates(States(0, 1.4));
  ASSERT_FALSE(w.AddRow(Truth(0, 10.25), Status(10.125), 0.1));
  ASSERT_FALSE(w.Close());
  const auto lines = Lines(path_);
  ASSERT_EQ(lines.size(), 2u);
  std::string expected = "0.100,10.1250,10.6250,10.2500,1.00000,0.00000";
  for (int i = 0; i < 8; ++i) expected += ",1.50000";
  for (int i = 0; i < 8; ++i) expected += "," + std::string(i == 0 ? "1.40000" : "1.4" + std::to_string(i) + "000");
  expected += ",0.03000,0.03000";
  for (int i = 0; i < 8; ++i) expected += ",0.250000";
  EXPECT_EQ(lines[1], expected);
}

TEST_F(SeriesWriterTest, RealTimeRowsTakeTheLatestValuesAtOnce) {
  SeriesWriter w(path_, kStep, false);
  w.TakeInstructions(Instr(0, 1.0));
  w.TakeStates(States(0, 1.0));
  w.TakeInstructions(Instr(kStep, 2.0));
  ASSERT_FALSE(w.AddRow(Truth(0, 10.0), Status(10.0), 0.0));
  ASSERT_FALSE(w.Close());
  const auto all = Lines(path_);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(Column(all[1], kInstr1), "2.00000");
  EXPECT_EQ(w.rows_incomplete(), 0u);
}

TEST_F(SeriesWriterTest, LockstepARowWaitsForTheSamplesOfItsOwnTime) {
  SeriesWriter w(path_, kStep, true);
  const std::int64_t t = 20 * kStep;
  w.TakeInstructions(Instr(t - kStep, 1.0));
  w.TakeStates(States(t - kStep, 1.0));
  ASSERT_FALSE(w.AddRow(Truth(t, 10.0), Status(10.0), 0.1));
  w.TakeInstructions(Instr(t, 2.0));
  ASSERT_FALSE(w.Flush(false));  // the winch states of t are not in: the row waits
  w.TakeStates(States(t, 3.0));
  ASSERT_FALSE(w.Flush(false));
  ASSERT_FALSE(w.Close());
  const auto lines = Lines(path_);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(Column(lines[1], kInstr1), "2.00000");
  EXPECT_EQ(Column(lines[1], kSpeed1), "3.00000");
  EXPECT_EQ(w.rows_incomplete(), 0u);
}

TEST_F(SeriesWriterTest, LockstepASampleThatWillNeverComeWritesTheRowWithTheLatestAndCountsIt) {
  SeriesWriter w(path_, kStep, true);
  const std::int64_t t = 20 * kStep;
  ASSERT_FALSE(w.AddRow(Truth(t, 10.0), Status(10.0), 0.1));
  w.TakeInstructions(Instr(t, 2.0));
  w.TakeStates(States(t + kStep, 4.0));  // the states of t were lost: a later one is in
  ASSERT_FALSE(w.Flush(false));
  ASSERT_FALSE(w.AddRow(Truth(t + 20 * kStep, 10.5), Status(10.5), 0.2));  // waits
  EXPECT_EQ(w.rows_incomplete(), 1u);
  ASSERT_FALSE(w.Close());  // the waiting row goes out too, with the latest values, counted
  const auto lines = Lines(path_);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(Column(lines[1], kInstr1), "2.00000");
  EXPECT_EQ(Column(lines[1], kSpeed1), "4.00000");
  EXPECT_EQ(w.rows_incomplete(), 2u);
}

TEST_F(SeriesWriterTest, LockstepAnEmptySlotIsNotTakenForASampleOfTimeZero) {
  SeriesWriter w(path_, kStep, true);
  ASSERT_FALSE(w.AddRow(Truth(0, 10.0), Status(10.0), 0.0));
  ASSERT_FALSE(w.Flush(false));
  ASSERT_FALSE(w.Close());
  EXPECT_EQ(w.rows_incomplete(), 1u);  // written at the end, without samples of its own
}

TEST(SeriesWriter, AFileThatCannotBeOpenedIsNamed) {
  try {
    SeriesWriter w("/nonexistent/dir/s.csv", kStep, true);
    FAIL() << "no error";
  } catch (const SeriesOpenError& e) {
    EXPECT_STREQ(e.what(), "cannot open '/nonexistent/dir/s.csv' for writing");
  }
}

TEST(SeriesWriter, AFileThatCannotBeWrittenIsNamedOnceAndTakesNoMoreRows) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  SeriesWriter w("/dev/full", kStep, false);
  std::optional<std::string> err;
  for (int i = 0; i < 2000 && !err; ++i) err = w.AddRow(Truth(i * kStep, 10.0), Status(10.0), i * 0.005);
  if (!err) err = w.Close();
  ASSERT_TRUE(err);
  EXPECT_EQ(*err, "cannot write '/dev/full': No space left on device");
  EXPECT_FALSE(w.is_open());
  EXPECT_FALSE(w.AddRow(Truth(0, 10.0), Status(10.0), 0.0));
  EXPECT_FALSE(w.Close());
}

// The rows the sink takes: the file's, with or without a file, and on after the file failed.
struct RowLog : SeriesRowSink {
  std::vector<SignalRow> rows;
  void TakeRow(const SeriesRow& r) override { rows.push_back(SignalsOf(r, 12.5)); }
};

TEST(SeriesWriter, EachRowGoesToTheSinkWithItsSignals) {
  RowLog log;
  SeriesWriter w("", kStep, true, &log);  // no file: the rows for the sink alone
  EXPECT_FALSE(w.is_open());
  EXPECT_TRUE(w.taking());
  w.TakeInstructions(Instr(0, 1.5));
  w.TakeStates(States(0, 1.4));
  hil_MissionStatus st = Status(10.0);
  st.state = hil_MISSION_DIVING;
  st.phase = hil_DIVE_PHASE_CRUISING;
  ASSERT_FALSE(w.AddRow(Truth(0, 10.2), st, 0.0));
  ASSERT_FALSE(w.AddRow(Truth(kStep, 10.3), st, 0.005));  // its samples do not come: written at the close
  EXPECT_EQ(log.rows.size(), 1u);
  ASSERT_FALSE(w.Close());
  ASSERT_EQ(log.rows.size(), 2u);
  EXPECT_FALSE(w.taking());
  const SignalRow& r = log.rows[0];
  using config::Signal;
  using config::SignalSlot;
  const auto v = [&](Signal k, int winch = 0) { return r.values[static_cast<std::size_t>(SignalSlot(k, winch))]; };
  EXPECT_EQ(r.t_s, 0.0);
  EXPECT_EQ(r.phase, 2);
  EXPECT_EQ(r.state, 2);
  EXPECT_DOUBLE_EQ(v(Signal::kDepth), 10.0);
  EXPECT_DOUBLE_EQ(v(Signal::kPlannedDepth), 10.5);
  EXPECT_DOUBLE_EQ(v(Signal::kDepthError), -0.5);
  EXPECT_DOUBLE_EQ(v(Signal::kTrueDepth), 10.2);
  EXPECT_NEAR(v(Signal::kHeel), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(v(Signal::kCanBusLoad), 12.5);
  EXPECT_DOUBLE_EQ(v(Signal::kWinchSpeed, 2), 1.42);
  EXPECT_DOUBLE_EQ(v(Signal::kWinchInstruction, 2), 1.5);
  EXPECT_NEAR(v(Signal::kWinchSpeedError, 2), -0.08, 1e-12);
  EXPECT_NEAR(v(Signal::kWinchSpeedErrorPct, 2), -0.08 / 1.5 * 100.0, 1e-9);
  // Idle: no depth error; an instruction below 0.1 m/min: no error in percent.
  hil_MissionStatus idle = Status(10.0);
  hil_WinchSpeedInstructions rest = Instr(0, 0.05);
  hil_WinchStates states = States(0, 0.0);
  hil_GroundTruth g = Truth(0, 10.0);
  const SignalRow i = SignalsOf({g, idle, rest, states, 0.0}, std::nan(""));
  EXPECT_TRUE(std::isnan(i.values[static_cast<std::size_t>(SignalSlot(Signal::kDepthError))]));
  EXPECT_TRUE(std::isnan(i.values[static_cast<std::size_t>(SignalSlot(Signal::kWinchSpeedErrorPct, 0))]));
  EXPECT_TRUE(std::isnan(i.values[static_cast<std::size_t>(SignalSlot(Signal::kCanBusLoad))]));
}

TEST(SeriesWriter, TheSinkTakesTheRowsAfterTheFileFailed) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  RowLog log;
  SeriesWriter w("/dev/full", kStep, false, &log);
  int errors = 0;
  for (int i = 0; i < 2000; ++i) errors += w.AddRow(Truth(i * kStep, 10.0), Status(10.0), i * 0.005) ? 1 : 0;
  errors += w.Close() ? 1 : 0;
  EXPECT_EQ(errors, 1);  // named once
  EXPECT_EQ(log.rows.size(), 2000u);
}

}  // namespace
}  // namespace hil::rig
