// The report of one rig run: a self-contained HTML page (verdict, figures, node health, alarms)
// plus its PNG figures, and an index page linking the reports of many runs. Used by `hil-rig`
// after a scenario run; the figures are drawn by RenderPng (gnuplot).
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace hil::report {

/// One acceptance criterion of the scenario and its outcome.
struct ReportCriterion {
  std::string name;
  double value = 0;        ///< measured value; not shown when !evaluated
  double limit = 0;        ///< the limit it is compared against
  bool evaluated = false;  ///< false -> the table says "not evaluated" (e.g. run aborted)
  bool passed = false;     ///< meaningful only if evaluated
};

/// Health counters of one rig node at the end of the run.
struct ReportNode {
  std::string name;
  std::string state;  ///< lifecycle state, e.g. "active"
  double period_ms = 0;
  double latency_p99_us = 0;
  double latency_max_us = 0;
  std::uint64_t overruns = 0;
  std::uint64_t messages_received = 0;
  std::uint64_t messages_sent = 0;
  std::uint64_t errors = 0;
  bool alive = false;  ///< heartbeat seen at the end of the run
};

/// One alarm raised during the run.
struct ReportAlarm {
  double t_s = 0;          ///< simulated time it was raised
  std::string source;      ///< node or component that raised it
  std::string severity;    ///< e.g. "warning", "critical"
  std::uint32_t code = 0;  ///< the source's alarm code (docs/icd.md)
  std::string text;
  bool acknowledged = false;
};

/// One fault of the scenario's plan, as the run saw it (its events on hil/fault_event).
struct ReportFault {
  std::size_t index = 0;
  std::string kind;                                           ///< "sensor_bias", "can_loss", ...
  std::string target;                                         ///< "depth2", "T3", "from_plant", ...
  double began_s = std::numeric_limits<double>::quiet_NaN();  ///< the series' time; NaN: not seen
  double ended_s = std::numeric_limits<double>::quiet_NaN();  ///< NaN: not seen (or until the end)
};

/// One operator command of the run (the scenario's mission as played), marked on every figure.
struct ReportCommand {
  double t_s = 0;                ///< the series' time it was sent
  std::string text;              ///< e.g. "start 40 m at 1.5 m/min", "hold"
  double speed_m_per_min = 0.0;  ///< a start's commanded speed (the speed error's reference); 0 otherwise
  double target_depth_m = 0.0;   ///< a start's target depth (the final depth error's reference); 0 otherwise
};

/// The limits the figures show: those the verdict judges against (the scenario's criteria,
/// Section II.E's by default) and the planner's attitude safety range (params.yaml). The
/// caller fills them; a limit that is not positive is not drawn.
struct ReportLimits {
  double final_depth_error_m = 0.0;  ///< |measured - target| at the end < this
  double speed_error_avg_pct = 0.0;  ///< mean |speed error| in the cruise phase < this
  double heel_max_deg = 0.0;         ///< hard limit, |heel| <= this
  double trim_max_deg = 0.0;         ///< hard limit, |trim| <= this
  double heel_safe_deg = 0.0;        ///< safety range, |heel| < this
  double trim_safe_deg = 0.0;        ///< safety range, |trim| < this
};

/// Everything the report of one run shows. Strings are UTF-8 and are HTML-escaped when written.
struct RunReportInput {
  std::string scenario_name;  ///< page title
  std::string scenario_file;
  std::string rig_version;  ///< hil::build::Version()
  std::string rig_commit;   ///< hil::build::Commit()
  std::string date;         ///< the run's start, "YYYY-MM-DD hh:mm:ss UTC"
  std::string host;         ///< the host the run ran on
  std::uint64_t seed = 0;   ///< the scenario's seed
  std::string mode;         ///< e.g. "lockstep", "realtime"
  bool passed = false;      ///< the overall verdict (banner)
  double simulated_s = 0;
  double wall_s = 0;  ///< real-time factor = simulated_s / wall_s ("n/a" if wall_s <= 0)
  std::vector<ReportCriterion> criteria;
  std::vector<ReportNode> nodes;
  std::vector<ReportAlarm> alarms;
  std::vector<ReportFault> faults;      ///< marked on every figure, and listed
  std::vector<ReportCommand> commands;  ///< marked on every figure
  ReportLimits limits;
  /// The run's time series as CSV (header line first) with the columns t_s, depth_m,
  /// planned_depth_m, true_depth_m, heel_deg, trim_deg, instr1_m_per_min .. instr8_m_per_min,
  /// speed1_m_per_min .. speed8_m_per_min, sync_error_tension_m_per_min,
  /// sync_error_mooring_m_per_min (valve*_v and other columns are ignored). Winches 1-4 are
  /// the tension winches T1..T4, 5-8 the mooring winches M1..M4. Empty or non-existent ->
  /// the report is written with a note that the series is missing, and without figures.
  std::filesystem::path series_csv;
};

/// The files WriteRunReport wrote.
struct RunReportFiles {
  std::filesystem::path html;               ///< out_dir / "report.html"
  std::vector<std::filesystem::path> pngs;  ///< the figures drawn; empty if none was
};

/// The figures WriteRunReport draws, in the page's order.
inline constexpr const char* kReportFigures[] = {"depth.png", "speed_error.png", "attitude.png", "winch_speeds.png",
                                                 "sync_errors.png"};

/// Writes the report of one run into `out_dir` (created if needed):
///  - the figures of kReportFigures, drawn by RenderPng (each with its gnuplot script, *.gp,
///    next to it) from in.series_csv and two CSV files derived from it:
///      depth.png: planned and measured depth; below, the depth error (measured - planned and
///        true - planned); below that the distance to the target (|measured - target|, the
///        quantity the verdict judges at the end) against limits.final_depth_error_m;
///      speed_error.png: the speed error in the cruise phase (the true depth rate over 2 s
///        against the commanded speed, %) and its running mean of magnitudes, the quantity the
///        verdict judges, against +-limits.speed_error_avg_pct;
///      attitude.png: heel and trim against the safety range and the hard limits, the legend
///        naming their largest magnitude;
///      winch_speeds.png: per winch group (tension T1-T4, mooring M1-M4) the instructed and
///        measured speeds, and below each the measured minus the instructed speed (every
///        sample grey, each winch's mean over 1/250 of the run in its colour);
///      sync_errors.png: the synchronisation errors of the two groups, a panel each (every
///        sample grey, the mean over the same window);
///    figures.csv holds the columns these figures draw (the planned depth without the rows
///    before hil-master's first plan, the depth, speed and winch speed errors, the
///    limits as constant columns) and attitude.csv the heel and trim columns with the attitude
///    limits;
///    every operator command and every fault's begin and end is a dashed vertical line on
///    every figure;
///  - report.html, one self-contained page (inline CSS, figures embedded as data: URIs) with
///    the scenario name, the PASS/FAIL banner, a header (rig version and commit, date, host,
///    scenario file, seed, mode, simulated and wall time, the real-time factor), the verdict
///    table, the faults (when and on what), the figures, the node-health table and the alarm
///    list.
/// Overwrites these files; any old figure not redrawn is removed.
///
/// The leading rows whose planned depth reads 0 m while the measured depth does not have no
/// plan yet (hil-master plans once it has taken the first command): their planned depth is left
/// out.
///
/// If the series is missing (see RunReportInput::series_csv), or gnuplot is not on PATH, the
/// page shows a visible note in place of the figures and no PNG is written.
///
/// Throws std::runtime_error naming the path if out_dir cannot be created, the series CSV
/// exists but cannot be read (or is not a regular file, has no header, lacks a column, or has
/// a row too short), or a file cannot be written; rethrows RenderPng's errors other than
/// "gnuplot not found".
RunReportFiles WriteRunReport(const RunReportInput& in, const std::filesystem::path& out_dir);

/// One run listed on the index page.
struct IndexEntry {
  std::string name;
  bool passed = false;
  /// The run's report.html, relative to the index page's directory (an absolute path is made
  /// relative to it).
  std::filesystem::path report_html;
  std::string failing;  ///< the failing criteria, e.g. "max heel, sync error"; may be empty
  std::string result;   ///< the result column's word; empty: PASS or FAIL by `passed`
};

/// Writes `index_html` (its directory is created if needed): the title, "N of M runs passed",
/// and a table of the runs in the given order with the name linked to its report, PASS/FAIL
/// and the failing criteria. Strings are HTML-escaped, links percent-encoded. Returns
/// index_html. Throws std::runtime_error naming the path if it cannot be written.
std::filesystem::path WriteIndex(const std::vector<IndexEntry>& runs, const std::filesystem::path& index_html,
                                 const std::string& title);

/// `text` with & < > " ' replaced by &amp; &lt; &gt; &quot; &#39;, safe in HTML text and in
/// quoted attribute values.
std::string HtmlEscape(std::string_view text);

/// Standard base64 (RFC 4648, alphabet A-Z a-z 0-9 + /, '=' padding, no line breaks) of the
/// bytes `data`, e.g. "Man" -> "TWFu", "Ma" -> "TWE=", "M" -> "TQ==".
std::string Base64Encode(std::string_view data);

}  // namespace hil::report
