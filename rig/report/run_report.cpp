#include "rig/report/run_report.hpp"

#include "interfaces/file/write_file.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "rig/report/plot.hpp"

namespace hil::report {

namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------
// Files

std::string ReadBinary(const fs::path& path, std::string_view who) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error(fmt::format("{}: cannot open '{}': {}", who, path.string(), std::strerror(errno)));
  }
  std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw std::runtime_error(fmt::format("{}: cannot read '{}'", who, path.string()));
  return bytes;
}

// Whole or not at all (a report cut short by a full disk must not stand as the run's).
void WriteText(const fs::path& path, const std::string& text, std::string_view who) {
  try {
    file::WriteFileAtomically(path, text);
  } catch (const file::WriteError& e) {
    throw std::runtime_error(fmt::format("{}: {}", who, e.what()));
  }
}

// Creates `dir` and its parents; `for_file`, if given, is named in the error message.
void CreateDirectory(const fs::path& dir, std::string_view who, const fs::path& for_file = {}) {
  if (dir.empty()) return;  // the current directory
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw std::runtime_error(fmt::format("{}: cannot create directory '{}'{}: {}", who, dir.string(),
                                         for_file.empty() ? std::string() : fmt::format(" for '{}'", for_file.string()),
                                         ec ? ec.message() : std::string("not a directory")));
  }
}

// ---------------------------------------------------------------------------------------------
// The series CSV

constexpr const char* kWho = "WriteRunReport";

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = std::min(line.find(',', begin), line.size());
    fields.push_back(line.substr(begin, end - begin));
    if (end == line.size()) break;
    begin = end + 1;
  }
  return fields;
}

// The CSV's text split into lines (without '\r'), blank lines dropped; lines[0] is the header.
struct Csv {
  std::vector<std::string> lines;
  std::vector<std::string> header;
};

Csv ReadSeries(const fs::path& path) {
  if (!fs::is_regular_file(path)) {
    throw std::runtime_error(fmt::format("{}: series CSV '{}' is not a regular file", kWho, path.string()));
  }
  std::istringstream text(ReadBinary(path, kWho));
  Csv csv;
  for (std::string line; std::getline(text, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty()) csv.lines.push_back(std::move(line));
  }
  if (csv.lines.empty()) {
    throw std::runtime_error(fmt::format("{}: series CSV '{}' is empty (no header line)", kWho, path.string()));
  }
  for (const auto f : SplitFields(csv.lines[0])) csv.header.emplace_back(f);
  return csv;
}

std::vector<std::string> RequiredColumns() {
  std::vector<std::string> c = {"t_s", "depth_m", "planned_depth_m", "true_depth_m", "heel_deg", "trim_deg"};
  for (int i = 1; i <= 8; ++i) c.push_back(fmt::format("instr{}_m_per_min", i));
  for (int i = 1; i <= 8; ++i) c.push_back(fmt::format("speed{}_m_per_min", i));
  c.emplace_back("sync_error_tension_m_per_min");
  c.emplace_back("sync_error_mooring_m_per_min");
  return c;
}

void CheckColumns(const Csv& csv, const fs::path& path) {
  std::vector<std::string> missing;
  for (const auto& c : RequiredColumns()) {
    if (std::find(csv.header.begin(), csv.header.end(), c) == csv.header.end()) {
      missing.push_back(c);
    }
  }
  if (!missing.empty()) {
    throw std::runtime_error(
        fmt::format("{}: series CSV '{}' lacks column(s) {}", kWho, path.string(), fmt::join(missing, ", ")));
  }
}

std::size_t ColumnIndex(const Csv& csv, std::string_view name) {
  return static_cast<std::size_t>(std::find(csv.header.begin(), csv.header.end(), name) - csv.header.begin());
}

// A number for the CSV files: %.6g, and NaN as an empty field (gnuplot leaves a gap there).
std::string Num(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string(); }

// A limit as drawn: NaN (no line) unless positive (ReportLimits).
double Limit(double v) { return v > 0 ? v : std::numeric_limits<double>::quiet_NaN(); }

// The series' numeric columns, parsed; a field that is not a number is NaN.
struct Columns {
  std::vector<double> t, depth, planned, truth, heel, trim, sync_tension, sync_mooring;
  std::array<std::vector<double>, 8> instr, speed;
};

double Parse(std::string_view f) {
  double v = std::numeric_limits<double>::quiet_NaN();
  const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
  return r.ec == std::errc() ? v : std::numeric_limits<double>::quiet_NaN();
}

Columns ParseColumns(const Csv& csv, const fs::path& series) {
  std::vector<std::size_t> idx = {ColumnIndex(csv, "t_s"),
                                  ColumnIndex(csv, "depth_m"),
                                  ColumnIndex(csv, "planned_depth_m"),
                                  ColumnIndex(csv, "true_depth_m"),
                                  ColumnIndex(csv, "heel_deg"),
                                  ColumnIndex(csv, "trim_deg"),
                                  ColumnIndex(csv, "sync_error_tension_m_per_min"),
                                  ColumnIndex(csv, "sync_error_mooring_m_per_min")};
  for (int w = 1; w <= 8; ++w) idx.push_back(ColumnIndex(csv, fmt::format("instr{}_m_per_min", w)));
  for (int w = 1; w <= 8; ++w) idx.push_back(ColumnIndex(csv, fmt::format("speed{}_m_per_min", w)));
  const std::size_t need = *std::max_element(idx.begin(), idx.end()) + 1;
  Columns c;
  std::vector<double>* plain[] = {&c.t,    &c.depth, &c.planned,      &c.truth,
                                  &c.heel, &c.trim,  &c.sync_tension, &c.sync_mooring};
  constexpr std::size_t kPlain = std::size(plain);
  for (std::size_t n = 1; n < csv.lines.size(); ++n) {
    const auto fields = SplitFields(csv.lines[n]);
    if (fields.size() < need) {
      throw std::runtime_error(fmt::format("{}: series CSV '{}' line {} has {} field(s), the header {}", kWho,
                                           series.string(), n + 1, fields.size(), csv.header.size()));
    }
    for (std::size_t k = 0; k < kPlain; ++k) plain[k]->push_back(Parse(fields[idx[k]]));
    for (std::size_t w = 0; w < 8; ++w) {
      c.instr[w].push_back(Parse(fields[idx[kPlain + w]]));
      c.speed[w].push_back(Parse(fields[idx[kPlain + 8 + w]]));
    }
  }
  return c;
}

// Writes t_s, heel_deg, trim_deg and the attitude limits as constant columns.
void WriteAttitudeCsv(const Columns& c, const ReportLimits& lim, const fs::path& out) {
  std::string text =
      "t_s,heel_deg,trim_deg,heel_safe_max_deg,heel_safe_min_deg,heel_hard_max_deg,heel_hard_min_deg,"
      "trim_safe_max_deg,trim_safe_min_deg,trim_hard_max_deg,trim_hard_min_deg\n";
  const std::string constants =
      fmt::format(",{},{},{},{},{},{},{},{}", Num(Limit(lim.heel_safe_deg)), Num(-Limit(lim.heel_safe_deg)),
                  Num(Limit(lim.heel_max_deg)), Num(-Limit(lim.heel_max_deg)), Num(Limit(lim.trim_safe_deg)),
                  Num(-Limit(lim.trim_safe_deg)), Num(Limit(lim.trim_max_deg)), Num(-Limit(lim.trim_max_deg)));
  for (std::size_t i = 0; i < c.t.size(); ++i)
    fmt::format_to(std::back_inserter(text), "{},{},{}{}\n", Num(c.t[i]), Num(c.heel[i]), Num(c.trim[i]), constants);
  WriteText(out, text, kWho);
}

// The depth rates are differences over this window: the series prints depths to 0.1 mm, which
// over 2 s is 0.2 % of the slowest dive speed of Section II.E (1.5 m/min).
constexpr double kRateWindowS = 2.0;
// A row is in the cruise phase when the planned depth moves at the commanded speed, to this
// fraction of it (the ramps of the planner's speed profile are left out).
constexpr double kCruiseTolerance = 0.01;

// Each winch's measured minus instructed speed is also drawn as its mean over a window this
// fraction of the run: the raw differences of four winches fill a band at 10 rows a second,
// their means are lines a reader can tell apart (about one every 4 px of a 1000 px figure).
constexpr double kSmoothedPointsAcross = 250.0;

// The window of those means, s: the run's span over kSmoothedPointsAcross.
double SmoothingWindowS(const Columns& c) {
  return c.t.size() < 2 ? 0.0 : (c.t.back() - c.t.front()) / kSmoothedPointsAcross;
}

// The mean of v over the rows within window_s / 2 of each row's time (non-finite values left
// out; NaN where none is finite).
std::vector<double> WindowMean(const std::vector<double>& t, const std::vector<double>& v, double window_s) {
  const std::size_t n = t.size();
  std::vector<double> sum(n + 1, 0.0), count(n + 1, 0.0), mean(n, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < n; ++i) {
    const bool ok = std::isfinite(v[i]);
    sum[i + 1] = sum[i] + (ok ? v[i] : 0.0);
    count[i + 1] = count[i] + (ok ? 1.0 : 0.0);
  }
  for (std::size_t i = 0, a = 0, b = 0; i < n; ++i) {
    while (t[i] - t[a] > window_s / 2) ++a;
    while (b < n && t[b] - t[i] <= window_s / 2) ++b;
    if (count[b] > count[a]) mean[i] = (sum[b] - sum[a]) / (count[b] - count[a]);
  }
  return mean;
}

// The start in effect at t: the latest at or before t (nullptr before the first).
const ReportCommand* StartAt(const std::vector<ReportCommand>& commands, double t) {
  const ReportCommand* start = nullptr;
  for (const ReportCommand& c : commands)
    if (c.t_s <= t && c.speed_m_per_min > 0.0) start = &c;
  return start;
}

// Writes figures.csv: t_s; the planned, measured and true depths (the planned one left out in
// the leading rows where it reads 0 m and the measured depth does not: no plan yet);
// the depth errors; the distance to the target and its limit; the speed error in the cruise phase, its running mean of
// magnitudes and their limit; each winch's instructed and measured speeds, their difference and
// its mean over SmoothingWindowS; the synchronisation errors and their means over it.
void WriteFiguresCsv(Columns c, const RunReportInput& in, const fs::path& out) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < c.t.size() && c.planned[i] == 0.0 && c.depth[i] != 0.0; ++i) c.planned[i] = nan;
  std::string text =
      "t_s,planned_depth_m,depth_m,true_depth_m,depth_error_m,true_depth_error_m,target_error_m,"
      "depth_limit_m,speed_error_pct,speed_error_mean_abs_pct,speed_limit_max_pct,speed_limit_min_pct";
  for (int w = 1; w <= 8; ++w)
    fmt::format_to(std::back_inserter(text),
                   ",instr{0}_m_per_min,speed{0}_m_per_min,speed_error{0}_m_per_min,speed_error{0}_mean_m_per_min", w);
  text +=
      ",sync_error_tension_m_per_min,sync_error_tension_mean_m_per_min,sync_error_mooring_m_per_min,"
      "sync_error_mooring_mean_m_per_min\n";
  const double window_s = SmoothingWindowS(c);
  const std::vector<double> sync_tension_mean = WindowMean(c.t, c.sync_tension, window_s),
                            sync_mooring_mean = WindowMean(c.t, c.sync_mooring, window_s);
  std::array<std::vector<double>, 8> winch_error, winch_mean;
  for (std::size_t w = 0; w < 8; ++w) {
    for (std::size_t i = 0; i < c.t.size(); ++i) winch_error[w].push_back(c.speed[w][i] - c.instr[w][i]);
    winch_mean[w] = WindowMean(c.t, winch_error[w], window_s);
  }
  const double dlim = Limit(in.limits.final_depth_error_m), vlim = Limit(in.limits.speed_error_avg_pct);
  const std::size_t n = c.t.size();
  double sum_abs = 0.0;
  std::size_t cruise_rows = 0;
  for (std::size_t i = 0; i < n; ++i) {
    // The rows kRateWindowS / 2 before and after this one.
    std::size_t a = i, b = i;
    while (a > 0 && c.t[i] - c.t[a] < kRateWindowS / 2) --a;
    while (b + 1 < n && c.t[b] - c.t[i] < kRateWindowS / 2) ++b;
    double error_pct = nan;
    const ReportCommand* start = StartAt(in.commands, c.t[i]);
    const double dt = c.t[b] - c.t[a], speed = start != nullptr ? start->speed_m_per_min : 0.0;
    const double target_error = start != nullptr ? std::abs(c.depth[i] - start->target_depth_m) : nan;
    if (dt >= kRateWindowS * (1 - kCruiseTolerance) && speed > 0.0) {
      const double planned_rate = (c.planned[b] - c.planned[a]) / dt * 60.0;  // m/min
      const double true_rate = (c.truth[b] - c.truth[a]) / dt * 60.0;
      if (std::abs(std::abs(planned_rate) - speed) <= kCruiseTolerance * speed) {
        // Positive when faster than commanded, as the verdict's (towards the target).
        error_pct = 100.0 * (true_rate * (planned_rate >= 0 ? 1.0 : -1.0) - speed) / speed;
        sum_abs += std::abs(error_pct);
        ++cruise_rows;
      }
    }
    const double mean_abs = cruise_rows > 0 ? sum_abs / static_cast<double>(cruise_rows) : nan;
    fmt::format_to(std::back_inserter(text), "{},{},{},{},{},{},{},{},{},{},{},{}", Num(c.t[i]), Num(c.planned[i]),
                   Num(c.depth[i]), Num(c.truth[i]), Num(c.depth[i] - c.planned[i]), Num(c.truth[i] - c.planned[i]),
                   Num(target_error), Num(dlim), Num(error_pct), Num(mean_abs), Num(vlim), Num(-vlim));
    for (std::size_t w = 0; w < 8; ++w)
      fmt::format_to(std::back_inserter(text), ",{},{},{},{}", Num(c.instr[w][i]), Num(c.speed[w][i]),
                     Num(winch_error[w][i]), Num(winch_mean[w][i]));
    fmt::format_to(std::back_inserter(text), ",{},{},{},{}\n", Num(c.sync_tension[i]), Num(sync_tension_mean[i]),
                   Num(c.sync_mooring[i]), Num(sync_mooring_mean[i]));
  }
  WriteText(out, text, kWho);
}

// ---------------------------------------------------------------------------------------------
// The figures

// Okabe-Ito colours, one per winch of a panel.
constexpr const char* kWinchColours[] = {"#0072b2", "#d55e00", "#009e73", "#cc79a7"};
constexpr const char* kSafetyStyle = "lines lw 1.5 dt 2 lc rgb '#e69f00'";
constexpr const char* kHardStyle = "lines lw 1.5 dt 4 lc rgb '#c00000'";
constexpr const char* kSampleStyle = "lines lw 0.5 lc rgb '#b0b0b0'";
constexpr const char* kFaultColour = "#c00000";
constexpr const char* kCommandColour = "#006d2c";

Figure TimeFigure(const char* title) {
  Figure f;
  f.title = title;
  f.xcolumn = "t_s";
  f.xlabel = "time (s)";
  return f;
}

Figure DepthFigure(const ReportLimits& lim) {
  Figure f = TimeFigure("Depth, its error, and the distance to the target against the final depth error's limit");
  const std::string limit = fmt::format("limit {:g} m (at the end)", lim.final_depth_error_m);
  f.panels = {Panel{"depth (m)",
                    {Curve{"planned_depth_m", "planned", "lines lw 2 dt 2 lc rgb '#000000'"},
                     Curve{"depth_m", "measured", "lines lw 1.5 lc rgb '#0072b2'"}}},
              Panel{"depth error (m)",
                    {Curve{"depth_error_m", "measured − planned", "lines lw 1.5 lc rgb '#0072b2'"},
                     Curve{"true_depth_error_m", "true − planned", "lines lw 1.5 lc rgb '#d55e00'"}}},
              Panel{"distance to the\ntarget (m)",
                    {Curve{"target_error_m", "|measured − target|", "lines lw 1.5 lc rgb '#0072b2'"},
                     Curve{"depth_limit_m", limit, kHardStyle}}}};
  return f;
}

Figure SpeedErrorFigure(const ReportLimits& lim) {
  Figure f = TimeFigure("Speed error in the cruise phase, against its limit");
  f.height_px_per_panel = 360;
  f.panels = {Panel{"speed error (%)",
                    {Curve{"speed_error_pct", "error (rate over 2 s)", "lines lw 1 lc rgb '#0072b2'"},
                     Curve{"speed_error_mean_abs_pct", "mean |error| (judged)", "lines lw 2.5 lc rgb '#000000'"},
                     Curve{"speed_limit_max_pct", fmt::format("limit ±{:g} %", lim.speed_error_avg_pct), kHardStyle},
                     Curve{"speed_limit_min_pct", "", kHardStyle, false}}}};
  return f;
}

// The largest magnitude of v (0 if none is finite).
double MaxAbs(const std::vector<double>& v) {
  double m = 0.0;
  for (const double x : v)
    if (std::isfinite(x)) m = std::max(m, std::abs(x));
  return m;
}

// `max_abs`: the largest |value| over the run, named in the legend (the hard limit is judged
// against it).
Panel AttitudePanel(const char* what, const char* column, const char* prefix, double safe, double hard,
                    double max_abs) {
  Panel p{fmt::format("{} (°)", what),
          {Curve{column, fmt::format("{} (max |{}| {:.3g}°)", what, what, max_abs), "lines lw 2 lc rgb '#0072b2'"}}};
  p.curves.push_back(
      Curve{fmt::format("{}_safe_max_deg", prefix), fmt::format("safety range ±{:g}°", safe), kSafetyStyle});
  p.curves.push_back(Curve{fmt::format("{}_safe_min_deg", prefix), "", kSafetyStyle, false});
  p.curves.push_back(Curve{fmt::format("{}_hard_max_deg", prefix), fmt::format("hard limit ±{:g}°", hard), kHardStyle});
  p.curves.push_back(Curve{fmt::format("{}_hard_min_deg", prefix), "", kHardStyle, false});
  return p;
}

Figure AttitudeFigure(const ReportLimits& lim, const Columns& c) {
  Figure f = TimeFigure("Attitude against the safety range and the hard limits");
  f.panels = {AttitudePanel("heel", "heel_deg", "heel", lim.heel_safe_deg, lim.heel_max_deg, MaxAbs(c.heel)),
              AttitudePanel("trim", "trim_deg", "trim", lim.trim_safe_deg, lim.trim_max_deg, MaxAbs(c.trim))};
  return f;
}

void WinchPanels(Figure& f, const char* group, const char* prefix, int first, double window_s) {
  Panel speeds{fmt::format("{} winches\nspeed (m/min)", group), {}};
  Panel errors{fmt::format("{} winches\nmeasured − instructed\n(m/min)", group), {}};
  for (int k = 0; k < 4; ++k) {
    const int w = first + k;
    const char* colour = kWinchColours[k];
    speeds.curves.push_back(Curve{fmt::format("instr{}_m_per_min", w), fmt::format("{}{} instructed", prefix, k + 1),
                                  fmt::format("lines lw 1.5 dt 2 lc rgb '{}'", colour)});
    speeds.curves.push_back(Curve{fmt::format("speed{}_m_per_min", w), fmt::format("{}{} measured", prefix, k + 1),
                                  fmt::format("lines lw 1 lc rgb '{}'", colour)});
    // Each sample grey, under the winches' means in their colours.
    errors.curves.insert(errors.curves.begin() + k,
                         Curve{fmt::format("speed_error{}_m_per_min", w), "each sample", kSampleStyle, k == 0});
    errors.curves.push_back(Curve{fmt::format("speed_error{}_mean_m_per_min", w),
                                  fmt::format("{}{}, mean over {:.2g} s", prefix, k + 1, window_s),
                                  fmt::format("lines lw 1.5 lc rgb '{}'", colour)});
  }
  f.panels.push_back(speeds);
  f.panels.push_back(errors);
}

Figure WinchFigure(double window_s) {
  Figure f = TimeFigure("Winch speeds: instructed (dashed) and measured, per group");
  WinchPanels(f, "tension", "T", 1, window_s);
  WinchPanels(f, "mooring", "M", 5, window_s);
  return f;
}

Panel SyncPanel(const char* group, const char* column, const char* colour, double window_s) {
  return Panel{fmt::format("{} winches\nsync error (m/min)", group),
               {Curve{fmt::format("sync_error_{}_m_per_min", column), "each sample", kSampleStyle},
                Curve{fmt::format("sync_error_{}_mean_m_per_min", column), fmt::format("mean over {:.2g} s", window_s),
                      fmt::format("lines lw 1.5 lc rgb '{}'", colour)}}};
}

Figure SyncFigure(double window_s) {
  Figure f = TimeFigure("Synchronisation errors (the spread of each group's speeds)");
  f.panels = {SyncPanel("tension", "tension", "#0072b2", window_s),
              SyncPanel("mooring", "mooring", "#d55e00", window_s)};
  return f;
}

// One figure slot of the page: its image, or the note shown instead.
struct FigureSlot {
  std::string file;  // e.g. "depth.png"
  std::string caption;
  fs::path png;      // empty if not drawn
  std::string note;  // shown if not drawn
};

// ---------------------------------------------------------------------------------------------
// HTML

constexpr const char* kCss = R"(
body{font-family:system-ui,sans-serif;margin:2em auto;max-width:1100px;color:#222;padding:0 1em}
h1{margin-bottom:.2em}
.banner{font-size:1.6em;font-weight:bold;padding:.4em .8em;border-radius:4px;color:#fff;display:inline-block}
.pass{background:#1a7f37}.fail{background:#c62828}
table{border-collapse:collapse;margin:.5em 0 1.5em}
th,td{border:1px solid #ccc;padding:.25em .6em;text-align:left}
th{background:#f0f0f0}td.num{text-align:right;font-variant-numeric:tabular-nums}
td.ok{color:#1a7f37;font-weight:bold}td.bad{color:#c62828;font-weight:bold}td.ne{color:#777;font-style:italic}
tr.bad td{background:#fdecea}
.note{border-left:4px solid #e69f00;background:#fff8e1;padding:.5em 1em}
figure{margin:1em 0}figure img{max-width:100%;border:1px solid #ddd}
dl.meta{display:grid;grid-template-columns:max-content auto;gap:.2em 1em}dl.meta dt{font-weight:bold}dl.meta dd{margin:0}
)";

std::string Esc(std::string_view s) { return HtmlEscape(s); }

std::string G(double v) { return fmt::format("{:.6g}", v); }

void Head(std::string& h, std::string_view title) {
  h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  h += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  fmt::format_to(std::back_inserter(h), "<title>{}</title>\n<style>{}</style>\n</head>\n<body>\n", Esc(title), kCss);
}

void CriteriaTable(std::string& h, const std::vector<ReportCriterion>& criteria) {
  h += "<h2>Verdict</h2>\n";
  if (criteria.empty()) {
    h += "<p class=\"note\">No acceptance criteria.</p>\n";
    return;
  }
  h += "<table class=\"criteria\">\n<tr><th>criterion</th><th>value</th><th>limit</th>"
       "<th>result</th></tr>\n";
  for (const auto& c : criteria) {
    const char* row = c.evaluated && !c.passed ? "criterion bad" : "criterion";
    const char* cls = !c.evaluated ? "ne" : c.passed ? "ok" : "bad";
    const char* result = !c.evaluated ? "not evaluated" : c.passed ? "PASS" : "FAIL";
    fmt::format_to(std::back_inserter(h),
                   "<tr class=\"{}\"><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}"
                   "</td><td class=\"{}\">{}</td></tr>\n",
                   row, Esc(c.name), c.evaluated ? G(c.value) : "—", G(c.limit), cls, result);
  }
  h += "</table>\n";
}

void NodeTable(std::string& h, const std::vector<ReportNode>& nodes) {
  h += "<h2>Node health</h2>\n";
  if (nodes.empty()) {
    h += "<p class=\"note\">No node reported.</p>\n";
    return;
  }
  h += "<table class=\"nodes\">\n<tr><th>node</th><th>state</th><th>alive</th>"
       "<th>period (ms)</th><th>latency p99 (µs)</th><th>latency max (µs)</th>"
       "<th>overruns</th><th>received</th><th>sent</th><th>errors</th></tr>\n";
  for (const auto& n : nodes) {
    const bool bad = !n.alive || n.errors > 0 || n.overruns > 0;
    fmt::format_to(std::back_inserter(h),
                   "<tr class=\"{}\"><td>{}</td><td>{}</td><td class=\"{}\">{}</td>"
                   "<td class=\"num\">{}</td><td class=\"num\">{:.1f}</td>"
                   "<td class=\"num\">{:.1f}</td><td class=\"num\">{}</td>"
                   "<td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>"
                   "</tr>\n",
                   bad ? "node bad" : "node", Esc(n.name), Esc(n.state), n.alive ? "ok" : "bad", n.alive ? "yes" : "NO",
                   G(n.period_ms), n.latency_p99_us, n.latency_max_us, n.overruns, n.messages_received, n.messages_sent,
                   n.errors);
  }
  h += "</table>\n";
}

void AlarmTable(std::string& h, const std::vector<ReportAlarm>& alarms) {
  fmt::format_to(std::back_inserter(h), "<h2>Alarms ({})</h2>\n", alarms.size());
  if (alarms.empty()) {
    h += "<p>No alarm was raised.</p>\n";
    return;
  }
  h += "<table class=\"alarms\">\n<tr><th>time (s)</th><th>source</th><th>severity</th>"
       "<th>code</th><th>text</th><th>acknowledged</th></tr>\n";
  for (const auto& a : alarms) {
    fmt::format_to(std::back_inserter(h),
                   "<tr class=\"alarm\"><td class=\"num\">{:.3f}</td><td>{}</td><td>{}</td>"
                   "<td class=\"num\">{}</td><td>{}</td><td>{}</td></tr>\n",
                   a.t_s, Esc(a.source), Esc(a.severity), a.code, Esc(a.text), a.acknowledged ? "yes" : "no");
  }
  h += "</table>\n";
}

void FaultTable(std::string& h, const std::vector<ReportFault>& faults) {
  if (faults.empty()) return;
  fmt::format_to(std::back_inserter(h), "<h2>Faults ({})</h2>\n", faults.size());
  h += "<table class=\"faults\">\n<tr><th>#</th><th>kind</th><th>target</th><th>began (s)</th>"
       "<th>ended (s)</th></tr>\n";
  const auto when = [](double t) { return std::isfinite(t) ? fmt::format("{:.3f}", t) : std::string("-"); };
  for (const auto& f : faults)
    fmt::format_to(std::back_inserter(h),
                   "<tr class=\"fault\"><td class=\"num\">{}</td><td>{}</td><td>{}</td><td class=\"num\">{}</td>"
                   "<td class=\"num\">{}</td></tr>\n",
                   f.index, Esc(f.kind), Esc(f.target), when(f.began_s), when(f.ended_s));
  h += "</table>\n";
}

// Each fault's begin and end as marks on a figure; a fault shorter than 2 % of the run is one
// mark (with its duration), so that its two labels do not overlap.
void MarkFaults(Figure& fig, const std::vector<ReportFault>& faults, double run_s) {
  for (const ReportFault& f : faults) {
    const std::string what = fmt::format("fault {} {} {}", f.index, f.kind, f.target);
    const double d = f.ended_s - f.began_s;
    if (std::isfinite(d) && d < 0.02 * run_s) {
      fig.marks.push_back({f.began_s, fmt::format("{} ({:g} s)", what, d), kFaultColour});
      continue;
    }
    fig.marks.push_back({f.began_s, what, kFaultColour});
    fig.marks.push_back({f.ended_s, what + " ends", kFaultColour});
  }
}

void MarkCommands(Figure& fig, const std::vector<ReportCommand>& commands) {
  for (const ReportCommand& c : commands) fig.marks.push_back({c.t_s, c.text, kCommandColour});
}

void Figures(std::string& h, const std::vector<FigureSlot>& slots) {
  h += "<h2>Figures</h2>\n";
  for (const auto& s : slots) {
    if (s.png.empty()) {
      fmt::format_to(std::back_inserter(h), "<p class=\"note figure-missing\">{}: figure not drawn. {}</p>\n",
                     Esc(s.caption), Esc(s.note));
      continue;
    }
    fmt::format_to(std::back_inserter(h),
                   "<figure><img alt=\"{}\" src=\"data:image/png;base64,{}\">"
                   "<figcaption>{} ({})</figcaption></figure>\n",
                   Esc(s.caption), Base64Encode(ReadBinary(s.png, kWho)), Esc(s.caption), Esc(s.file));
  }
}

// Percent-encodes all but unreserved characters and '/', for an href.
std::string UrlPath(std::string_view path) {
  std::string out;
  for (const char ch : path) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '.' ||
        c == '_' || c == '~' || c == '/') {
      out += ch;
    } else {
      fmt::format_to(std::back_inserter(out), "%{:02X}", c);
    }
  }
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::string HtmlEscape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Base64Encode(std::string_view data) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((data.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= data.size(); i += 3) {
    const std::uint32_t v = static_cast<std::uint32_t>(static_cast<unsigned char>(data[i])) << 16 |
                            static_cast<std::uint32_t>(static_cast<unsigned char>(data[i + 1])) << 8 |
                            static_cast<unsigned char>(data[i + 2]);
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += kAlphabet[v >> 6 & 63];
    out += kAlphabet[v & 63];
  }
  const std::size_t rest = data.size() - i;
  if (rest > 0) {
    std::uint32_t v = static_cast<std::uint32_t>(static_cast<unsigned char>(data[i])) << 16;
    if (rest == 2) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(data[i + 1])) << 8;
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += rest == 2 ? kAlphabet[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

RunReportFiles WriteRunReport(const RunReportInput& in, const fs::path& out_dir) {
  CreateDirectory(out_dir, kWho);

  const char* captions[] = {
      "Depth: planned and measured; the depth error; the distance to the target against the final depth error's "
      "limit",
      "Speed error in the cruise phase and its running mean of magnitudes (judged) against the limit",
      "Heel and trim against the safety range and the hard limits",
      "Winch speeds per group, instructed and measured, and their difference",
      "Synchronisation errors",
  };
  static_assert(std::size(captions) == std::size(kReportFigures));
  std::vector<FigureSlot> slots;
  for (std::size_t i = 0; i < std::size(kReportFigures); ++i) slots.push_back({kReportFigures[i], captions[i], {}, {}});
  std::string missing_note;
  if (in.series_csv.empty()) {
    missing_note = "The time series is missing: no series CSV was given.";
  } else if (!fs::exists(in.series_csv)) {
    missing_note = fmt::format("The time series is missing: '{}' does not exist.", in.series_csv.string());
  }

  RunReportFiles files;
  files.html = out_dir / "report.html";
  if (missing_note.empty()) {
    const Csv csv = ReadSeries(in.series_csv);
    CheckColumns(csv, in.series_csv);
    if (!GnuplotAvailable()) {
      for (auto& s : slots) {
        s.note = "gnuplot not found: install the Debian package gnuplot-nox.";
      }
    } else {
      const Columns columns = ParseColumns(csv, in.series_csv);
      const fs::path attitude_csv = out_dir / "attitude.csv", figures_csv = out_dir / "figures.csv";
      WriteAttitudeCsv(columns, in.limits, attitude_csv);
      WriteFiguresCsv(columns, in, figures_csv);
      Figure figures[] = {DepthFigure(in.limits), SpeedErrorFigure(in.limits), AttitudeFigure(in.limits, columns),
                          WinchFigure(SmoothingWindowS(columns)), SyncFigure(SmoothingWindowS(columns))};
      static_assert(std::size(figures) == std::size(kReportFigures));
      for (Figure& fig : figures) {
        MarkCommands(fig, in.commands);
        MarkFaults(fig, in.faults, in.simulated_s);
      }
      const fs::path sources[] = {figures_csv, figures_csv, attitude_csv, figures_csv, figures_csv};
      for (std::size_t i = 0; i < slots.size(); ++i) {
        const fs::path png = out_dir / slots[i].file;
        RenderPng(figures[i], sources[i], png);
        slots[i].png = png;
        files.pngs.push_back(png);
      }
    }
  } else {
    for (auto& s : slots) s.note = missing_note;
  }
  for (const auto& s : slots) {
    if (s.png.empty()) {
      std::error_code ignored;
      fs::remove(out_dir / s.file, ignored);  // a stale figure must not pass for this run's
    }
  }

  std::string h;
  Head(h, in.scenario_name);
  fmt::format_to(std::back_inserter(h), "<h1>{}</h1>\n", Esc(in.scenario_name));
  fmt::format_to(std::back_inserter(h), "<p class=\"banner {}\">{}</p>\n", in.passed ? "pass" : "fail",
                 in.passed ? "PASS" : "FAIL");
  const std::string rtf = in.wall_s > 0 ? fmt::format("{:.2f}", in.simulated_s / in.wall_s) : std::string("n/a");
  fmt::format_to(std::back_inserter(h),
                 "<dl class=\"meta\"><dt>rig</dt><dd class=\"version\">hil-rig {}</dd>"
                 "<dt>commit</dt><dd class=\"commit\">{}</dd><dt>date</dt><dd class=\"date\">{}</dd>"
                 "<dt>host</dt><dd class=\"host\">{}</dd><dt>scenario</dt><dd class=\"scenario\">{}</dd>"
                 "<dt>scenario file</dt><dd>{}</dd><dt>seed</dt><dd class=\"seed\">{}</dd>"
                 "<dt>mode</dt><dd class=\"mode\">{}</dd>"
                 "<dt>simulated time</dt><dd>{:.3f} s</dd><dt>wall time</dt><dd>{:.3f} s</dd>"
                 "<dt>real-time factor</dt><dd class=\"rtf\">{}</dd></dl>\n",
                 Esc(in.rig_version), Esc(in.rig_commit), Esc(in.date), Esc(in.host), Esc(in.scenario_name),
                 Esc(in.scenario_file), in.seed, Esc(in.mode), in.simulated_s, in.wall_s, rtf);
  if (!missing_note.empty()) {
    fmt::format_to(std::back_inserter(h), "<p class=\"note series-missing\">{}</p>\n", Esc(missing_note));
  }
  CriteriaTable(h, in.criteria);
  FaultTable(h, in.faults);
  Figures(h, slots);
  NodeTable(h, in.nodes);
  AlarmTable(h, in.alarms);
  h += "</body>\n</html>\n";
  WriteText(files.html, h, kWho);
  return files;
}

fs::path WriteIndex(const std::vector<IndexEntry>& runs, const fs::path& index_html, const std::string& title) {
  constexpr const char* who = "WriteIndex";
  CreateDirectory(index_html.parent_path(), who, index_html);
  const fs::path base = fs::absolute(index_html).parent_path();
  const auto passed =
      static_cast<std::size_t>(std::count_if(runs.begin(), runs.end(), [](const IndexEntry& e) { return e.passed; }));

  std::string h;
  Head(h, title);
  fmt::format_to(std::back_inserter(h), "<h1>{}</h1>\n", Esc(title));
  fmt::format_to(std::back_inserter(h),
                 "<p class=\"banner {}\"><span class=\"count\">{} of {} "
                 "runs passed</span></p>\n",
                 passed == runs.size() ? "pass" : "fail", passed, runs.size());
  h += "<table class=\"runs\">\n<tr><th>run</th><th>result</th><th>failing criteria</th></tr>\n";
  for (const auto& r : runs) {
    fs::path link = r.report_html;
    if (link.is_absolute()) {
      const fs::path relative = link.lexically_relative(base);
      if (!relative.empty()) link = relative;
    }
    fmt::format_to(std::back_inserter(h),
                   "<tr class=\"{}\"><td><a href=\"{}\">{}</a></td><td class=\"{}\">{}</td>"
                   "<td>{}</td></tr>\n",
                   r.passed ? "run" : "run bad", Esc(UrlPath(link.generic_string())), Esc(r.name),
                   r.passed ? "ok" : "bad", Esc(r.result.empty() ? (r.passed ? "PASS" : "FAIL") : r.result),
                   Esc(r.failing));
  }
  h += "</table>\n</body>\n</html>\n";
  WriteText(index_html, h, who);
  return index_html;
}

}  // namespace hil::report
