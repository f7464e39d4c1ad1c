// The run report's time series (docs/operating.md, "Run report"): one CSV row per ground-truth
// sample, with the mission status of its instant and the winch speed instructions and winch
// states of its time. Each row completed is also handed to a sink: the expectations of the
// scenario are judged on the same rows (rig/monitor/expectations.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "hil.h"
#include "rig/monitor/expectations.hpp"

namespace hil::rig {

/// The series file could not be opened; the message names the file.
class SeriesOpenError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One completed row of the series.
struct SeriesRow {
  const hil_GroundTruth& truth;
  const hil_MissionStatus& status;                 ///< of the ground truth's instant
  const hil_WinchSpeedInstructions& instructions;  ///< of its time (lockstep), the latest (real time)
  const hil_WinchStates& states;                   ///< the same
  double t_s;                                      ///< its time for people (series.csv's t_s)
};

/// Takes each row as it is completed, in time order.
class SeriesRowSink {
 public:
  virtual ~SeriesRowSink() = default;
  virtual void TakeRow(const SeriesRow& row) = 0;
};

/// The signals of a row (config::Signal), with the drive network's load `can_bus_load_pct`
/// (NaN: none measured yet).
SignalRow SignalsOf(const SeriesRow& row, double can_bus_load_pct);

/// Writes the series. In lockstep a row takes the instructions and winch states stamped with
/// its ground truth's own time, which may arrive after it: rows wait until both are there, so
/// that the file is the same in every run. A sample of the row's time that is missing while a
/// later one of its topic is in will never come (reliable delivery is in order): the row is then
/// written with the latest values and counted. In real time every row takes the latest of each.
class SeriesWriter {
 public:
  /// Rows matched by time within this many steps of the newest sample.
  static constexpr std::size_t kRing = 64;

  /// Opens `path` for writing and writes the header (an empty path: no file, the rows go to
  /// `sink` alone). `step_period_ns`: the speed loop's step (the instructions' and winch states'
  /// period); `lockstep`: match rows by time; `sink`: takes every row completed (may be null).
  SeriesWriter(const std::string& path, std::int64_t step_period_ns, bool lockstep, SeriesRowSink* sink = nullptr);

  /// hil/winch_speed_instructions, as taken.
  void TakeInstructions(const hil_WinchSpeedInstructions& i);
  /// hil/winch_states, as taken.
  void TakeStates(const hil_WinchStates& s);

  /// The row of ground truth `g` with mission status `status`; `t_s` is its time for people.
  /// Nothing once the file has failed. Then writes what is complete, as Flush(false).
  std::optional<std::string> AddRow(const hil_GroundTruth& g, const hil_MissionStatus& status, double t_s);

  /// Writes the rows that are complete (`all`: every row waiting, with the latest values where
  /// its own are missing). On a write error: the file is closed with the rows written so far and
  /// the error is returned ("cannot write 'PATH': REASON"), once.
  std::optional<std::string> Flush(bool all);

  /// Writes every row waiting and closes the file; the error as Flush's, if any.
  std::optional<std::string> Close();

  /// The file is open (not failed, not closed).
  bool is_open() const { return file_ != nullptr; }
  /// Rows are still taken: the file is open, or a sink takes them (until Close).
  bool taking() const { return !closed_ && (file_ != nullptr || sink_ != nullptr); }
  /// Lockstep: rows written without their own instant's instructions or winch states.
  std::uint64_t rows_incomplete() const { return rows_incomplete_; }

 private:
  struct Row {
    hil_GroundTruth truth;
    hil_MissionStatus status;
    double t_s;
  };
  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::size_t Slot(std::int64_t t) const;
  std::string Failed(int err);

  std::string path_;
  std::int64_t step_period_ns_;
  bool lockstep_;
  std::unique_ptr<std::FILE, FileCloser> file_;
  SeriesRowSink* sink_ = nullptr;
  bool closed_ = false;
  std::deque<Row> pending_;
  std::array<hil_WinchSpeedInstructions, kRing> instr_ring_{};
  std::array<hil_WinchStates, kRing> states_ring_{};
  hil_WinchSpeedInstructions instr_{};  ///< the latest taken
  hil_WinchStates states_{};            ///< the latest taken
  bool have_instr_ = false, have_states_ = false;
  std::uint64_t rows_incomplete_ = 0;
};

}  // namespace hil::rig
