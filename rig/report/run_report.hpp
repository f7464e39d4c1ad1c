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

/// Everything the report of one run shows. Strings are UTF-8 and are HTML-escaped when written.
struct RunReportInput {
  std::string scenario_name;  ///< page title
  std::string scenario_file;
  std::string mode;     ///< e.g. "lockstep", "realtime"
  bool passed = false;  ///< the overall verdict (banner)
  double simulated_s = 0;
  double wall_s = 0;  ///< real-time factor = simulated_s / wall_s ("n/a" if wall_s <= 0)
  std::vector<ReportCriterion> criteria;
  std::vector<ReportNode> nodes;
  std::vector<ReportAlarm> alarms;
  std::vector<ReportFault> faults;  ///< marked on every figure, and listed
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

/// Writes the report of one run into `out_dir` (created if needed):
///  - the figures depth.png, attitude.png, winch_speeds.png and sync_errors.png, drawn by
///    RenderPng from in.series_csv (each with its gnuplot script, *.gp, next to it), and
///    attitude.csv, the heel and trim columns plus the safety range (+-1.5 deg heel, +-1 deg
///    trim) and hard limits (+-3 deg heel, +-2 deg trim) as constant columns, which
///    attitude.png is drawn from;
///  - report.html, one self-contained page (inline CSS, figures embedded as data: URIs) with
///    the scenario name, the PASS/FAIL banner, mode, simulated and wall time, the real-time
///    factor, the verdict table, the faults (when and on what; each begin and end also a
///    dashed line on every figure), the four figures, the node-health table and the alarm list.
/// Overwrites these files; any old figure not redrawn is removed.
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
