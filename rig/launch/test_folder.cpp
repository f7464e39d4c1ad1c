// `hil-rig test DIR`: every scenario of a folder, each as its own `hil-rig run` (its own DDS
// domain and CAN channel), several at once, and one aggregate report.
#include <signal.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <list>
#include <map>
#include <optional>
#include <thread>

#include "config/fault_plan.hpp"
#include "interfaces/dds/domain_lease.hpp"
#include "interfaces/file/write_file.hpp"
#include "interfaces/time/deadline.hpp"
#include "rig/launch/junit.hpp"
#include "rig/launch/output.hpp"
#include "rig/launch/process.hpp"
#include "rig/launch/run.hpp"
#include "rig/report/run_report.hpp"

namespace hil::rig {
namespace {

constexpr int kMaxDomain = 232;  ///< the highest DDS domain of Cyclone's default port mapping
/// A scenario's domains: the run's, and the plant's when it has DDS faults (docs/operating.md).
constexpr int kDomainsPerScenario = 2;
namespace fs = std::filesystem;
/// The lines of a failed run's hil-rig.log that `hil-rig test` prints under its FAILED line.
constexpr std::size_t kFailedLogTailLines = 12;

/// Why the run in `out` failed, for the console: the criteria its summary.json names as failing,
/// or, with no summary (a refused start, a node that died), the last lines of its hil-rig.log.
std::string FailureDetail(const fs::path& out) {
  std::ifstream in(out / "summary.json");
  nlohmann::json j;
  try {
    if (in) in >> j;
  } catch (const std::exception&) {
    j = nullptr;
  }
  std::string text;
  if (j.is_object() && j.contains("failing") && j["failing"].is_array() && !j["failing"].empty()) {
    for (const auto& f : j["failing"])
      if (f.is_string()) text += "    failing: " + f.get<std::string>() + "\n";
    return text;
  }
  std::ifstream log(out / "hil-rig.log");
  std::list<std::string> tail;
  for (std::string line; std::getline(log, line);) {
    tail.push_back(line);
    if (tail.size() > kFailedLogTailLines) tail.pop_front();
  }
  for (const auto& line : tail) text += "    | " + line + "\n";
  return text.empty() ? "    (no summary.json and an empty hil-rig.log)\n" : text;
}
}  // namespace

int RunTestCommand(const TestArgs& a) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(a.dir, ec))
    if (e.is_regular_file() && (e.path().extension() == ".yaml" || e.path().extension() == ".yml"))
      files.push_back(e.path());
  if (ec) {
    std::fprintf(stderr, "hil-rig test: %s: %s; expected a folder of scenario files\n", a.dir.c_str(),
                 ec.message().c_str());
    return 2;
  }
  if (files.empty()) {
    std::fprintf(stderr, "hil-rig test: %s: no *.yaml scenario files; expected at least one\n", a.dir.c_str());
    return 2;
  }
  std::sort(files.begin(), files.end());
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const unsigned jobs = a.jobs > 0 ? a.jobs : std::max(1u, cores / 2);
  const std::string self = ExecutableDir() + "/hil-rig";
  // An earlier test's aggregate verdict leaves first (each run clears its own folder).
  try {
    PrepareOutputFolder(a.out_dir, TestOutputFiles(), /*logs=*/false);
  } catch (const OutputError& e) {
    std::fprintf(stderr, "hil-rig test: --out: %s\n", e.what());
    return 2;
  }
  // Two domains per scenario: its own, and the next for the plant of a scenario with DDS faults
  // (hil-faultbox's bridge between them). Cyclone's default port mapping admits domains 0..232: the
  // last scenario's second must be one.
  const long long span = kDomainsPerScenario * static_cast<long long>(files.size());
  if (a.domain_base >= 0 && a.domain_base + span - 1 > kMaxDomain) {
    std::fprintf(stderr,
                 "hil-rig test: --domain-base: %d with %zu scenarios (two domains each) gives domains up to %lld; "
                 "expected a base of at most %lld (domains 0..%d)\n",
                 a.domain_base, files.size(), a.domain_base + span - 1, kMaxDomain - span + 1, kMaxDomain);
    return 2;
  }
  std::printf("%zu scenarios from %s, %u at a time; output in %s\n", files.size(), a.dir.c_str(), jobs,
              a.out_dir.c_str());

  struct Slot {
    std::size_t index;
    unsigned cpu_slot;                      ///< the copy of the rig's lockstep CPUs this run is pinned to (--cpu-slot)
    std::optional<dds::DomainLease> lease;  ///< the run's two domains, held here while it runs (no --domain-base)
    std::optional<ChildProcess> proc;
  };
  std::vector<bool> cpu_slot_busy(jobs, false);
  std::list<Slot> running;  // erased from the middle; ChildProcess does not move-assign
  std::vector<std::optional<ExitStatus>> results(files.size());
  std::size_t next = 0;
  const time::MonotonicClock mono;
  const time::Stopwatch since_start(mono);
  while (next < files.size() || !running.empty()) {
    while (next < files.size() && running.size() < jobs) {
      const std::string name = files[next].stem().string();
      const fs::path out = fs::path(a.out_dir) / name;
      fs::create_directories(out);
      std::error_code old_log;
      fs::remove(out / "hil-rig.log", old_log);  // an earlier test's: this run's log starts empty
      // The lowest free CPU slot: concurrent runs pinned to distinct cores where the host has them.
      const auto free_slot = std::find(cpu_slot_busy.begin(), cpu_slot_busy.end(), false);
      const auto cpu_slot = static_cast<unsigned>(free_slot - cpu_slot_busy.begin());
      *free_slot = true;
      std::optional<dds::DomainLease> lease;
      if (a.domain_base < 0) {
        try {
          dds::DomainLeaseOptions o;
          o.count = kDomainsPerScenario;
          lease.emplace(dds::DomainLease::Acquire(o));
        } catch (const std::exception& e) {
          std::fprintf(stderr, "hil-rig test: no DDS domain for %s: %s\n", name.c_str(), e.what());
          return 2;
        }
      }
      const int domain = lease ? lease->first() : a.domain_base + kDomainsPerScenario * static_cast<int>(next);
      std::vector<std::string> argv{self,
                                    "run",
                                    files[next].string(),
                                    "--out",
                                    out.string(),
                                    "--domain",
                                    std::to_string(domain),
                                    "--no-progress",
                                    "--cpu-slot",
                                    std::to_string(cpu_slot)};
      if (!a.rig_file.empty()) argv.insert(argv.end(), {"--rig", a.rig_file});
      if (!a.mode.empty()) argv.insert(argv.end(), {"--mode", a.mode});
      Slot s{next, cpu_slot, std::move(lease), std::nullopt};
      s.proc.emplace(argv, (out / "hil-rig.log").string());
      std::printf("  started %-32s (domain %d)\n", name.c_str(), domain);
      std::fflush(stdout);
      running.push_back(std::move(s));
      ++next;
    }
    for (auto it = running.begin(); it != running.end();) {
      if (auto st = it->proc->Poll()) {
        results[it->index] = st;
        cpu_slot_busy[it->cpu_slot] = false;
        const bool ok = st->exited && st->code == 0;
        std::printf("  %-8s %-32s %s\n", ok ? "PASSED" : "FAILED", files[it->index].stem().c_str(),
                    ok ? "" : st->ToString().c_str());
        if (!ok) std::fputs(FailureDetail(fs::path(a.out_dir) / files[it->index].stem()).c_str(), stdout);
        std::fflush(stdout);
        it = running.erase(it);
      } else {
        ++it;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // polling children's exit
  }
  const double wall = since_start.ElapsedSeconds();

  std::vector<JUnitSuite> suites;
  nlohmann::ordered_json agg = nlohmann::ordered_json::array();
  std::size_t passed = 0;
  std::vector<report::IndexEntry> index;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string name = files[i].stem().string();
    const fs::path sum = fs::path(a.out_dir) / name / "summary.json";
    JUnitSuite s;
    s.name = name;
    nlohmann::ordered_json j;
    std::ifstream in(sum);
    const bool ok = results[i] && results[i]->exited && results[i]->code == 0;
    if (ok) ++passed;
    if (in) {
      try {
        in >> j;
      } catch (const std::exception&) {
        j = nullptr;
      }
    }
    if (j.is_object()) {
      s.time_s = j.value("wall_time_s", 0.0);
      for (const auto& c : j["criteria"]) {
        JUnitCase tc{c["name"].get<std::string>(), "", 0.0};
        if (!c["passed"].get<bool>() || !c["evaluated"].get<bool>())
          tc.failure = "value " + c["value"].dump() + " against limit " + c["limit"].dump();
        s.cases.push_back(tc);
      }
    }
    JUnitCase run{"run",
                  ok ? ""
                     : "hil-rig run: " + (results[i] ? results[i]->ToString() : std::string("not run")) + " (see " +
                           (fs::path(a.out_dir) / name / "hil-rig.log").string() + ")",
                  s.time_s};
    s.cases.push_back(run);
    suites.push_back(s);
    agg.push_back({{"scenario", name},
                   {"file", files[i].string()},
                   {"passed", ok},
                   {"summary", (fs::path(name) / "summary.json").string()}});
    std::string failing;
    if (j.is_object() && j.contains("failing"))
      for (const auto& f : j["failing"]) failing += (failing.empty() ? "" : ", ") + f.get<std::string>();
    else if (!ok) failing = "no summary";
    index.push_back({name, ok, fs::path(name) / "report.html", failing});
  }
  // The fault coverage: each kind of docs/scenarios.md, the scenarios whose plan has it (from
  // their summary.json), passed or failed. Printed when a scenario of the folder has faults.
  std::map<std::string, std::vector<std::pair<std::string, bool>>> covered;
  bool any_faults = false;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string name = files[i].stem().string();
    std::ifstream in(fs::path(a.out_dir) / name / "summary.json");
    nlohmann::json j;
    try {
      if (in) in >> j;
    } catch (const std::exception&) {
      j = nullptr;
    }
    if (!j.is_object() || !j.contains("faults")) continue;
    const bool ok = results[i] && results[i]->exited && results[i]->code == 0;
    std::vector<std::string> kinds;
    for (const auto& f : j["faults"]) kinds.push_back(f.value("kind", ""));
    std::sort(kinds.begin(), kinds.end());
    kinds.erase(std::unique(kinds.begin(), kinds.end()), kinds.end());
    for (const std::string& k : kinds) {
      covered[k].emplace_back(name, ok);
      any_faults = true;
    }
  }
  nlohmann::ordered_json coverage = nlohmann::ordered_json::object();
  if (any_faults) {
    std::size_t exercised = 0;
    for (config::FaultKind k : config::AllFaultKinds()) exercised += covered.count(std::string(FaultKindName(k)));
    std::printf("fault coverage: %zu of %zu kinds exercised\n", exercised, config::AllFaultKinds().size());
    for (config::FaultKind k : config::AllFaultKinds()) {
      const std::string kind(FaultKindName(k));
      nlohmann::ordered_json list = nlohmann::ordered_json::array();
      std::string line;
      for (const auto& [scenario, ok] : covered[kind]) {
        list.push_back({{"scenario", scenario}, {"passed", ok}});
        line += (line.empty() ? "" : ", ") + scenario + (ok ? "" : " (FAILED)");
      }
      coverage[kind] = list;
      std::printf("  %-16s %s\n", kind.c_str(), line.empty() ? "none" : line.c_str());
    }
  }
  // The aggregate verdict, each file whole or not at all; one that cannot be written fails the test.
  bool written = true;
  try {
    const fs::path page = report::WriteIndex(index, fs::path(a.out_dir) / "index.html", "hil-rig test " + a.dir);
    std::printf("reports: %s\n", page.c_str());
    WriteJUnit(fs::path(a.out_dir) / "junit.xml", suites);
    nlohmann::ordered_json sum{{"passed", passed == files.size()}, {"scenarios", agg}, {"wall_time_s", wall}};
    if (any_faults) sum["fault_coverage"] = coverage;
    file::WriteFileAtomically(fs::path(a.out_dir) / "summary.json",
                              sum.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-rig test: %s\n", e.what());
    written = false;
    std::error_code rm;
    for (const std::string& f : TestOutputFiles()) fs::remove(fs::path(a.out_dir) / f, rm);
  }
  std::printf("%zu of %zu scenarios passed in %.0f s; JUnit: %s/junit.xml\n", passed, files.size(), wall,
              a.out_dir.c_str());
  return written && passed == files.size() ? 0 : 1;
}

}  // namespace hil::rig
