#include "rig/cli/commands.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "config/params_loader.hpp"
#include "config/reproduce_loader.hpp"
#include "interfaces/time/deadline.hpp"
#include "rig/cli/paper_values.hpp"
#include "rig/report/plot.hpp"
#include "rig/report/table.hpp"

namespace hil::rig {
namespace {

using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

config::Params LoadParamsArg(const std::string& file) {
  return file.empty() ? config::DefaultParams() : config::LoadParams(file);
}

// Wall time of the simulations, for the report only: nothing in a simulation reads it.
class Stopwatch {
 public:
  double Seconds() const { return watch_.ElapsedSeconds(); }

 private:
  time::Stopwatch watch_{time::Monotonic()};
};

Json Stats(const AbsStats& s) { return Json{{"avg", s.avg}, {"max", s.max}, {"min", s.min}}; }

Json DiveJson(const DiveResult& r, double wall_s) {
  return Json{{"from_m", r.options.from_m},
              {"to_m", r.options.to_m},
              {"speed_m_per_min", r.options.speed_m_per_min},
              {"depth_error_m", Stats(r.depth_error_m)},
              {"velocity_error_m_per_min", Stats(r.velocity_error_m_per_min)},
              {"velocity_error_pct", Stats(r.velocity_error_pct)},
              {"alpha_deg", Stats(r.heel_deg)},
              {"beta_deg", Stats(r.trim_deg)},
              {"alpha_signed_deg", Stats(r.heel_signed_deg)},
              {"beta_signed_deg", Stats(r.trim_signed_deg)},
              {"max_tension_kn", r.max_tension_kn},
              {"final_alpha_deg", r.final_heel_deg},
              {"final_beta_deg", r.final_trim_deg},
              {"ends_in_safety_range", r.ends_in_safety_range},
              {"world", r.options.world.ideal ? "ideal" : "lake"},
              {"noise_scale", r.options.world.noise_scale},
              {"seed", r.options.seed},
              {"controller", ControllerName(r.options.controller)},
              {"final_depth_error_m", r.final_depth_error_m},
              {"requirements", {{"depth", r.req_depth}, {"speed", r.req_speed}, {"attitude", r.req_attitude}}},
              {"sim_time_s", r.sim_time_s},
              {"wall_time_s", wall_s}};
}

void WriteJson(const Json& j, const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) fs::create_directories(parent);
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << j.dump(2) << '\n';
  if (!f) throw std::runtime_error("cannot write " + path);
}

void PrintDiveTable(const DiveResult& r, const std::array<std::array<double, 3>, 5>* paper, const std::string& title) {
  std::vector<std::string> head{"parameter", "average", "maximum", "minimum"};
  if (paper) head = {"parameter", "paper avg", "rig avg", "paper max", "rig max", "paper min", "rig min"};
  report::ComparisonTable t(title, head);
  const std::array<std::pair<const char*, const AbsStats*>, 5> rows{
      {{"absolute depth error (m)", &r.depth_error_m},
       {"absolute velocity error (m/min)", &r.velocity_error_m_per_min},
       {"absolute velocity error (%)", &r.velocity_error_pct},
       {"absolute heel alpha (deg)", &r.heel_deg},
       {"absolute trim beta (deg)", &r.trim_deg}}};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const AbsStats& s = *rows[i].second;
    if (paper) t.AddRow({rows[i].first, (*paper)[i][0], s.avg, (*paper)[i][1], s.max, (*paper)[i][2], s.min});
    else t.AddRow({rows[i].first, s.avg, s.max, s.min});
  }
  t.Print(std::cout);
  auto yes = [](bool b) { return b ? "met" : "NOT MET"; };
  std::printf(
      "final depth error %.3f m. Section II.E: depth (< 0.5 m) %s, speed (< 5 %%) %s, attitude "
      "(|alpha| <= 3 deg, |beta| <= 2 deg) %s\n\n",
      r.final_depth_error_m, yes(r.req_depth), yes(r.req_speed), yes(r.req_attitude));
}

void WriteDiveFigure(const DiveResult& r, const fs::path& dir, const std::string& stem, const std::string& title) {
  fs::create_directories(dir);
  const fs::path csv = dir / (stem + ".csv");
  report::WriteCsv(r.series, csv);
  report::Figure f{title,
                   "t_s",
                   "time (s)",
                   {{"depth (m)", {{"planned_depth_m", "planned", "lines dt 2 lw 2"}, {"depth_m", "measured d_0", ""}}},
                    {"speed (m/min)",
                     {{"planned_speed_m_per_min", "planned", "lines dt 2 lw 2"}, {"speed_m_per_min", "platform", ""}}},
                    {"angle (deg)", {{"heel_deg", "heel alpha", ""}, {"trim_deg", "trim beta", ""}}},
                    {"winch speed (m/min)",
                     {{"winch1_m_per_min", "T1", ""},
                      {"winch2_m_per_min", "T2", ""},
                      {"winch3_m_per_min", "T3", ""},
                      {"winch4_m_per_min", "T4", ""}}}}};
  report::RenderPng(f, csv, dir / (stem + ".png"));
}

// The layer-3 and layer-2 benches of Section IV (Tables 1-4, Figs. 13-16) in one reading of the
// units of their uncertainty forms.
struct SectionIvRuns {
  SectionIvUnits units = SectionIvUnits::kCable;
  std::vector<SpeedBenchResult> regular, sudden;  ///< Tables 1, 2: index curve * 2 + controller
  std::vector<SyncBenchResult> sync;              ///< long-term off, on; transient off, on
};

constexpr std::array<Curve, 3> kCurves{Curve::kSinusoidal, Curve::kRamp, Curve::kDiving};
constexpr std::array<SpeedControllerKind, 2> kKinds{SpeedControllerKind::kArbfnnBsmc, SpeedControllerKind::kPid};
constexpr std::array<std::pair<SyncCase, bool>, 4> kSyncCases{{{SyncCase::kLongTerm, false},
                                                               {SyncCase::kLongTerm, true},
                                                               {SyncCase::kTransient, false},
                                                               {SyncCase::kTransient, true}}};

// The label of a reading in the printed titles.
std::string UnitsLabel(SectionIvUnits u) {
  return u == SectionIvUnits::kCable ? "[cable units: x1 = cable speed in m/min, lambda_1 in m/min/s]"
                                     : "[motor units: x1 = motor speed in rad/s, lambda_1 in rad/s^2]";
}

// What each state and uncertainty of (36) is measured in, for the JSON.
Json UnitsJson(SectionIvUnits u) {
  const bool cable = u == SectionIvUnits::kCable;
  return Json{{"x1", cable ? "cable speed, m/min" : "motor speed, rad/s"},
              {"lambda1", cable ? "m/min/s" : "rad/s^2"},
              {"x2", "motor torque T_s, N m"},
              {"lambda2", "N m/s"}};
}

// Prints Tables 1-4 and Fig. 15's figure of one reading and returns them as JSON.
Json PrintSectionIv(const SectionIvRuns& r) {
  const std::string label = UnitsLabel(r.units);
  report::ComparisonTable t1("Table 1 " + label + ": speed control under regularly changed uncertainties (m/min)",
                             {"curve", "parameter", "paper ABSMC", "rig ARBFNN-BSMC", "paper PID", "rig PID"});
  report::ComparisonTable t2("Table 2 " + label + ": adjusting period after the sudden change at 12 s",
                             {"curve", "parameter", "paper ABSMC", "rig ARBFNN-BSMC", "paper PID", "rig PID"});
  Json j1 = Json::array(), j2 = Json::array();
  for (std::size_t ci = 0; ci < kCurves.size(); ++ci) {
    const SpeedMetrics& a1 = r.regular[ci * 2].metrics;
    const SpeedMetrics& p1 = r.regular[ci * 2 + 1].metrics;
    const SpeedMetrics& a2 = r.sudden[ci * 2].metrics;
    const SpeedMetrics& p2 = r.sudden[ci * 2 + 1].metrics;
    const auto& pa = paper::kTable1Absmc[ci];
    const auto& pp = paper::kTable1Pid[ci];
    const char* cn = CurveName(kCurves[ci]);
    t1.AddRow({cn, "average |steady-state error|", pa[0], a1.avg_steady_error, pp[0], p1.avg_steady_error});
    t1.AddRow({"", "maximum |steady-state error|", pa[1], a1.max_steady_error, pp[1], p1.max_steady_error});
    t1.AddRow({"", "maximum overshoot (adjusting)", pa[2], a1.max_overshoot, pp[2], p1.max_overshoot});
    const auto& qa = paper::kTable2Absmc[ci];
    const auto& qp = paper::kTable2Pid[ci];
    t2.AddRow({cn, "maximum |error| (m/min)", qa[0], a2.max_abs_error, qp[0], p2.max_abs_error});
    t2.AddRow({"", "adjustment period (s)", qa[1], a2.adjustment_period_s, qp[1], p2.adjustment_period_s});
    auto count = [](double v) { return std::to_string(static_cast<int>(v)); };
    t2.AddRow({"", "oscillation times", count(qa[2]), count(a2.oscillation_times), count(qp[2]),
               count(p2.oscillation_times)});
    for (std::size_t ki = 0; ki < kKinds.size(); ++ki) {
      const SpeedMetrics& m1 = r.regular[ci * 2 + ki].metrics;
      const SpeedMetrics& m2 = r.sudden[ci * 2 + ki].metrics;
      j1.push_back({{"curve", cn},
                    {"controller", ControllerName(kKinds[ki])},
                    {"avg_abs_steady_state_error_m_per_min", m1.avg_steady_error},
                    {"max_abs_steady_state_error_m_per_min", m1.max_steady_error},
                    {"max_overshoot_m_per_min", m1.max_overshoot}});
      j2.push_back({{"curve", cn},
                    {"controller", ControllerName(kKinds[ki])},
                    {"max_abs_error_m_per_min", m2.max_abs_error},
                    {"adjustment_period_s", m2.adjustment_period_s},
                    {"oscillation_times", m2.oscillation_times}});
    }
  }
  for (std::size_t col = 2; col < 6; ++col) {
    t1.SetPrecision(col, 6);  // the motor reading's steady-state errors are ~1e-4 m/min
    t2.SetPrecision(col, 5);
  }
  t1.Print(std::cout);
  std::cout << '\n';
  t2.Print(std::cout);
  std::cout << '\n';

  report::ComparisonTable t34(
      "Tables 3-4 " + label + ": four tension winches, long-term different uncertainties after 7.5 s (m/min)",
      {"quantity", "paper no sync", "rig no sync", "paper sync", "rig sync"});
  const SyncBenchResult& s3 = r.sync[0];
  const SyncBenchResult& s4 = r.sync[1];
  for (std::size_t i = 0; i < 4; ++i)
    t34.AddRow({"V" + std::to_string(i + 1), paper::kTable3Speeds[i], s3.speeds_m_per_min[i], paper::kTable4Speeds[i],
                s4.speeds_m_per_min[i]});
  for (std::size_t i = 1; i < 4; ++i)
    t34.AddRow(
        {"e1" + std::to_string(i + 1), paper::kTable3E1[i - 1], s3.e[0][i], paper::kTable4E1[i - 1], s4.e[0][i]});
  t34.Print(std::cout);
  std::printf(
      "Fig. 15 %s (transient uncertainties at 10 s): largest |e_1i| %.4g m/min without sync, %.4g with; its mean "
      "from 10 s %.4g m/min without sync, %.4g with\n\n",
      label.c_str(), r.sync[2].max_abs_e1_m_per_min, r.sync[3].max_abs_e1_m_per_min, r.sync[2].mean_abs_e1_m_per_min,
      r.sync[3].mean_abs_e1_m_per_min);
  auto sync_json = [](const SyncBenchResult& s) {
    Json e = Json::array();
    for (const auto& row : s.e) e.push_back(row);
    return Json{{"speeds_m_per_min", s.speeds_m_per_min}, {"e", e}};
  };
  return Json{{"units", UnitsJson(r.units)},
              {"table1", j1},
              {"table2", j2},
              {"table3", sync_json(s3)},
              {"table4", sync_json(s4)},
              {"fig15",
               {{"max_abs_e1_no_sync_m_per_min", r.sync[2].max_abs_e1_m_per_min},
                {"max_abs_e1_sync_m_per_min", r.sync[3].max_abs_e1_m_per_min},
                {"mean_abs_e1_no_sync_m_per_min", r.sync[2].mean_abs_e1_m_per_min},
                {"mean_abs_e1_sync_m_per_min", r.sync[3].mean_abs_e1_m_per_min}}}};
}

// Figs. 13-16 of one reading as CSV series and PNGs in dir.
void WriteSectionIvFigures(const SectionIvRuns& r, const fs::path& dir) {
  fs::create_directories(dir);
  const std::string label = UnitsLabel(r.units);
  // Figs. 13-14: both controllers on one curve, as the paper draws them.
  for (std::size_t ci = 0; ci < kCurves.size(); ++ci)
    for (int sd = 0; sd < 2; ++sd) {
      const std::string stem = std::string(sd ? "fig14_" : "fig13_") + CurveName(kCurves[ci]);
      const auto& ar = (sd ? r.sudden : r.regular)[ci * 2].series;
      const auto& pr = (sd ? r.sudden : r.regular)[ci * 2 + 1].series;
      report::TimeSeries both({"t_s", "reference_m_per_min", "arbfnn_m_per_min", "pid_m_per_min",
                               "arbfnn_error_m_per_min", "pid_error_m_per_min"},
                              ar.Rows());
      const auto t = ar.Column("t_s"), ref = ar.Column("reference_m_per_min");
      const auto va = ar.Column("speed_m_per_min"), vp = pr.Column("speed_m_per_min");
      const auto ea = ar.Column("error_m_per_min"), ep = pr.Column("error_m_per_min");
      for (std::size_t k = 0; k < ar.Rows() && k < pr.Rows(); ++k) {
        const double row[] = {t[k], ref[k], va[k], vp[k], ea[k], ep[k]};
        both.Append(row);
      }
      const fs::path csv = dir / (stem + ".csv");
      report::WriteCsv(both, csv);
      report::RenderPng(
          {stem + (sd ? ": sudden change at 12 s (Table 2) " : ": regular uncertainties (Table 1) ") + label,
           "t_s",
           "time (s)",
           {{"speed (m/min)",
             {{"reference_m_per_min", "reference", "lines dt 2 lw 2"},
              {"arbfnn_m_per_min", "ARBFNN-BSMC", ""},
              {"pid_m_per_min", "PID", ""}}},
            {"error (m/min)", {{"arbfnn_error_m_per_min", "ARBFNN-BSMC", ""}, {"pid_error_m_per_min", "PID", ""}}}}},
          csv, dir / (stem + ".png"));
    }
  const std::array<const char*, 4> sync_names{"fig16a_no_sync", "fig16b_sync", "fig15a_no_sync", "fig15b_sync"};
  for (std::size_t i = 0; i < sync_names.size(); ++i) {
    const fs::path csv = dir / (std::string(sync_names[i]) + ".csv");
    report::WriteCsv(r.sync[i].series, csv);
    report::RenderPng({std::string(sync_names[i]) + " " + label,
                       "t_s",
                       "time (s)",
                       {{"speed (m/min)",
                         {{"v1_m_per_min", "winch 1", ""},
                          {"v2_m_per_min", "winch 2", ""},
                          {"v3_m_per_min", "winch 3", ""},
                          {"v4_m_per_min", "winch 4", ""}}}}},
                      csv, dir / (std::string(sync_names[i]) + ".png"));
  }
}

}  // namespace

int RunDiveCommand(const DiveArgs& a) {
  const config::Params p = LoadParamsArg(a.params_file);
  const double vmin = p.planner.min_speed_m_per_min, vmax = p.planner.max_speed_m_per_min;
  if (!(a.dive.speed_m_per_min >= vmin && a.dive.speed_m_per_min <= vmax)) {
    std::fprintf(stderr,
                 "hil-rig dive: --speed %g m/min is outside the speeds layer 1 accepts; expected %g..%g m/min "
                 "(planner.min_speed_m_per_min, planner.max_speed_m_per_min): slower, the platform's heave "
                 "oscillation alone exceeds Section II.E's 5 %% of the speed; faster, the winches' rated speed "
                 "(docs/controller.md)\n",
                 a.dive.speed_m_per_min, vmin, vmax);
    return 2;
  }
  std::fprintf(stderr, "dive %.1f m -> %.1f m at %.2f m/min (%s, sync %s, %s world, noise x%g, seed %llu)...\n",
               a.dive.from_m, a.dive.to_m, a.dive.speed_m_per_min, ControllerName(a.dive.controller),
               a.dive.sync ? "on" : "off", a.dive.world.ideal ? "ideal" : "lake", a.dive.world.noise_scale,
               static_cast<unsigned long long>(a.dive.seed));
  Stopwatch sw;
  const DiveResult r = RunDive(p, a.dive);
  const double wall = sw.Seconds();
  PrintDiveTable(r, nullptr,
                 "Dive " + report::Format(a.dive.from_m, 1) + " m to " + report::Format(a.dive.to_m, 1) + " m at " +
                     report::Format(a.dive.speed_m_per_min, 2) + " m/min");
  std::printf("heel alpha %.3f..%.3f deg, trim beta %.3f..%.3f deg; largest cable tension %.1f kN\n",
              r.heel_signed_deg.min, r.heel_signed_deg.max, r.trim_signed_deg.min, r.trim_signed_deg.max,
              r.max_tension_kn);
  std::printf("simulated %.1f s in %.3f s of wall time (%.0fx real time)\n", r.sim_time_s, wall, r.sim_time_s / wall);
  if (!a.json_file.empty()) WriteJson(DiveJson(r, wall), a.json_file);
  if (!a.out_dir.empty()) WriteDiveFigure(r, a.out_dir, "dive", "Dive (cf. Figs. 22-23)");
  return r.req_depth && r.req_speed && r.req_attitude ? 0 : 1;
}

int RunReproduceCommand(const ReproduceArgs& a) {
  const config::Params p = LoadParamsArg(a.params_file);
  const config::ReproduceParams rp =
      a.reproduce_file.empty() ? config::DefaultReproduceParams() : config::LoadReproduceParams(a.reproduce_file);

  // Every experiment is independent: run them on a small pool, store results by index so the
  // output does not depend on the order they finish in.
  std::array<SectionIvRuns, 2> section4;
  section4[0].units = SectionIvUnits::kCable;
  section4[1].units = SectionIvUnits::kMotor;
  std::vector<AttitudeBenchResult> attitude;
  std::vector<DiveResult> dives;
  std::vector<std::function<void()>> tasks;
  for (SectionIvRuns& runs : section4) {
    SectionIvRuns* const v = &runs;  // captured by value: the loop's reference ends with the loop
    v->regular.resize(kCurves.size() * kKinds.size(), SpeedBenchResult{{}, {{"t_s"}, 0}});
    v->sudden.resize(kCurves.size() * kKinds.size(), SpeedBenchResult{{}, {{"t_s"}, 0}});
    for (std::size_t ci = 0; ci < kCurves.size(); ++ci)
      for (std::size_t ki = 0; ki < kKinds.size(); ++ki) {
        const std::size_t idx = ci * 2 + ki;
        tasks.push_back(
            [&, v, ci, ki, idx] { v->regular[idx] = RunSpeedBench(p, rp, v->units, kCurves[ci], kKinds[ki], false); });
        tasks.push_back(
            [&, v, ci, ki, idx] { v->sudden[idx] = RunSpeedBench(p, rp, v->units, kCurves[ci], kKinds[ki], true); });
      }
    v->sync.resize(kSyncCases.size(), SyncBenchResult{{}, {}, 0, 0, {{"t_s"}, 0}});
    for (std::size_t i = 0; i < kSyncCases.size(); ++i)
      tasks.push_back(
          [&, v, i] { v->sync[i] = RunSyncBench(p, rp, v->units, kSyncCases[i].first, kSyncCases[i].second); });
  }
  const double h0 = rp.attitude.heel0_deg, t0 = rp.attitude.trim0_deg;
  const std::array<std::array<double, 3>, 6> att_cases{
      {{h0, t0, 80}, {h0, -t0, 80}, {-h0, t0, 80}, {-h0, -t0, 80}, {h0, t0, 60}, {h0, t0, 100}}};
  attitude.resize(6, AttitudeBenchResult{0, 0, 0, 0, 0, {{"t_s"}, 0}});
  for (std::size_t i = 0; i < 6; ++i)
    tasks.push_back(
        [&, i] { attitude[i] = RunAttitudeBench(p, rp, att_cases[i][0], att_cases[i][1], att_cases[i][2]); });
  dives.resize(2);
  std::array<double, 2> dive_wall{};
  const std::array<const config::LakeDiveParams*, 2> lake{&rp.dive1, &rp.dive2};
  for (std::size_t i = 0; i < 2; ++i)
    tasks.push_back([&, i] {
      DiveOptions o;
      o.from_m = lake[i]->from_m;
      o.to_m = lake[i]->to_m;
      o.speed_m_per_min = lake[i]->speed_m_per_min;
      o.heel0_deg = lake[i]->heel0_deg;
      o.trim0_deg = lake[i]->trim0_deg;
      o.settle_s = rp.dive_settle_s;
      Stopwatch sw;
      dives[i] = RunDive(p, o);
      dive_wall[i] = sw.Seconds();
    });
  // Longest first keeps both cores busy to the end.
  std::reverse(tasks.begin(), tasks.end());
  const unsigned jobs = a.jobs > 0 ? a.jobs : std::max(1u, std::thread::hardware_concurrency());
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex print;
  Stopwatch total;
  {
    std::vector<std::jthread> pool;
    for (unsigned w = 0; w < jobs; ++w)
      pool.emplace_back([&] {
        for (std::size_t i; (i = next.fetch_add(1)) < tasks.size();) {
          tasks[i]();
          const std::size_t d = done.fetch_add(1) + 1;
          std::lock_guard lock(print);
          std::fprintf(stderr, "\r[%2zu/%zu] simulations done (%.1f s)", d, tasks.size(), total.Seconds());
        }
      });
  }
  std::fprintf(stderr, "\n");

  Json j;
  // Tables 1-4 and Fig. 15, in the paper's units and in the motor's.
  j["variants"] = Json::object();
  for (const SectionIvRuns& v : section4) j["variants"][UnitsName(v.units)] = PrintSectionIv(v);

  // Layer 1.
  report::ComparisonTable tl("Figs. 17-21: attitude adjustment by layer 1 (dive at 2 m/min)",
                             {"alpha0 (deg)", "beta0 (deg)", "epsilon (m)", "settle time (s)", "overshoot (deg)"});
  Json jl = Json::array();
  for (const auto& r : attitude) {
    tl.AddRow({r.heel0_deg, r.trim0_deg, r.epsilon, r.settle_time_s, r.overshoot_deg});
    jl.push_back({{"alpha0_deg", r.heel0_deg},
                  {"beta0_deg", r.trim0_deg},
                  {"epsilon", r.epsilon},
                  {"settle_time_s", r.settle_time_s},
                  {"overshoot_deg", r.overshoot_deg}});
  }
  tl.SetPrecision(0, 1);
  tl.SetPrecision(1, 1);
  tl.SetPrecision(2, 0);
  tl.SetPrecision(3, 1);
  tl.Print(std::cout);
  std::cout << '\n';
  j["layer1"] = jl;

  // The lake dives.
  PrintDiveTable(dives[0], &paper::kTable6, "Table 6: first lake dive, 10 m to 40 m at 1.5 m/min");
  PrintDiveTable(dives[1], &paper::kTable7, "Table 7: second lake dive, 20 m to 50 m at 2.0 m/min");
  j["dives"] = Json::array({DiveJson(dives[0], dive_wall[0]), DiveJson(dives[1], dive_wall[1])});

  if (!a.json_file.empty()) WriteJson(j, a.json_file);
  if (!a.out_dir.empty()) {
    const fs::path dir = a.out_dir;
    fs::create_directories(dir);
    // Figs. 13-16 in the paper's units here, in the motor's in a folder of their own.
    WriteSectionIvFigures(section4[0], dir);
    WriteSectionIvFigures(section4[1], dir / UnitsName(section4[1].units));
    const std::array<const char*, 6> att_names{"fig17", "fig18", "fig19", "fig20", "fig21a_eps60", "fig21c_eps100"};
    for (std::size_t i = 0; i < 6; ++i) {
      const fs::path csv = dir / (std::string(att_names[i]) + ".csv");
      report::WriteCsv(attitude[i].series, csv, 10);
      const auto& ar = attitude[i];
      const std::string title = std::string(att_names[i]) + ": alpha0 " + report::Format(ar.heel0_deg, 1) +
                                " deg, beta0 " + report::Format(ar.trim0_deg, 1) + " deg, epsilon " +
                                report::Format(ar.epsilon, 0) + " m";
      report::RenderPng({title,
                         "t_s",
                         "time (s)",
                         {{"angle (deg)", {{"heel_deg", "heel alpha", ""}, {"trim_deg", "trim beta", ""}}},
                          {"depth (m)", {{"depth_m", "depth", ""}}}}},
                        csv, dir / (std::string(att_names[i]) + ".png"));
    }
    WriteDiveFigure(dives[0], dir, "fig22_dive1", "Fig. 22: 10 m to 40 m at 1.5 m/min");
    WriteDiveFigure(dives[1], dir, "fig23_dive2", "Fig. 23: 20 m to 50 m at 2.0 m/min");
  }
  std::fprintf(stderr, "reproduce: %zu simulations in %.1f s\n", tasks.size(), total.Seconds());
  return 0;
}

}  // namespace hil::rig
