// `hil-rig test DIR`: the selected scenarios of a folder (filters, tags, a shard), each as its own
// `hil-rig run` (its own DDS domain and CAN channel), several at once, and one aggregate report;
// `hil-rig merge`: the aggregate report of several shards' outputs.
#include <signal.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <list>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include "config/params_loader.hpp"
#include "config/scenario.hpp"
#include "interfaces/dds/domain_lease.hpp"
#include "interfaces/file/write_file.hpp"
#include "interfaces/time/deadline.hpp"
#include "rig/launch/format.hpp"
#include "rig/launch/junit.hpp"
#include "rig/launch/outcome.hpp"
#include "rig/launch/output.hpp"
#include "rig/launch/process.hpp"
#include "rig/launch/run.hpp"
#include "rig/report/run_report.hpp"

namespace hil::rig {
namespace {

constexpr int kMaxDomain = 232;  ///< the highest DDS domain of Cyclone's default port mapping
/// A scenario's domains: the run's, and the plant's when it has DDS faults (docs/operating.md).
constexpr int kDomainsPerScenario = 2;
/// How long a timed-out run gets between SIGTERM and SIGKILL (hil-rig stops its nodes in it).
constexpr std::chrono::milliseconds kStopGrace{10000};
/// How often the running children are polled for their exit.
constexpr std::chrono::milliseconds kPollPeriod{100};
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

/// One scenario of a test: its file, what the file says, and what became of its run.
struct Entry {
  std::string stem;  ///< the file's name without .yaml: the run's folder and JUnit suite
  fs::path file;
  fs::path run_dir;
  std::vector<std::string> tags;
  double timeout_s = 0.0;
  std::string parse_error;  ///< the file could not be read as a scenario
  Outcome outcome = Outcome::kSkipped;
  std::string message;  ///< why it is an error or skipped; empty otherwise
};

Json ReadJson(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return nullptr;
  try {
    return Json::parse(in);
  } catch (const std::exception&) {
    return nullptr;
  }
}

/// What became of a run that ended with `st` and left `run_dir`: its summary's outcome, or an
/// error naming how it ended when it has none (or its exit disagrees with it).
void Judge(Entry& e, const ExitStatus& st) {
  const Json sum = ReadJson(e.run_dir / "summary.json");
  const std::optional<Outcome> o = sum.is_object() && sum.contains("outcome") && sum["outcome"].is_string()
                                       ? ParseOutcome(sum["outcome"].get<std::string>())
                                       : std::nullopt;
  const bool exit_green = st.exited && st.code == 0;
  if (o && OutcomeIsGreen(*o) == exit_green) {
    e.outcome = *o;
    return;
  }
  e.outcome = Outcome::kError;
  if (st.exited && st.code == 2) e.message = "hil-rig run refused the scenario or the rig (exit code 2)";
  else if (!o) e.message = "hil-rig run: " + st.ToString() + ", and no summary.json";
  else e.message = "hil-rig run: " + st.ToString() + ", against its summary's outcome " + OutcomeName(*o);
}

/// The console's detail under a run that is not green: its failing criteria, or its log's tail.
std::string ConsoleDetail(const Entry& e) {
  const Json j = ReadJson(e.run_dir / "summary.json");
  std::string text;
  if (!e.message.empty()) text += "    " + e.message + "\n";
  if (j.is_object() && j.contains("failing") && j["failing"].is_array() && !j["failing"].empty()) {
    for (const auto& f : j["failing"])
      if (f.is_string()) text += "    failing: " + f.get<std::string>() + "\n";
    return text;
  }
  const std::string tail = FileTail(e.run_dir / "hil-rig.log", 12);
  std::string indented;
  for (std::size_t p = 0; p < tail.size();) {
    const std::size_t nl = tail.find('\n', p);
    indented += "    | " + tail.substr(p, nl - p) + "\n";
    p = nl == std::string::npos ? tail.size() : nl + 1;
  }
  return text + (indented.empty() ? "    (no summary.json and an empty hil-rig.log)\n" : indented);
}

const char* ConsoleWord(Outcome o) {
  switch (o) {
    case Outcome::kPassed:
      return "PASSED";
    case Outcome::kFailed:
      return "FAILED";
    case Outcome::kError:
      return "ERROR";
    case Outcome::kExpectedFailure:
      return "XFAIL";
    case Outcome::kUnexpectedPass:
      return "XPASS";
    case Outcome::kSkipped:
      return "SKIPPED";
  }
  return "?";
}

/// The aggregate report of `entries` in `out_dir`: junit.xml, summary.json and index.html, the
/// fault coverage printed; returns 0 when every entry is green, 1 if not, and 1 when a file
/// cannot be written (which then removes the others).
int WriteAggregate(const fs::path& out_dir, const std::vector<Entry>& entries, const std::string& title,
                   const Json& extra, double wall_s) {
  std::vector<JUnitSuite> suites;
  std::vector<report::IndexEntry> index;
  std::vector<CoverageRun> coverage_runs;
  Json list = Json::array();
  constexpr Outcome kOrder[] = {Outcome::kPassed,          Outcome::kFailed,         Outcome::kError,
                                Outcome::kExpectedFailure, Outcome::kUnexpectedPass, Outcome::kSkipped};
  std::map<Outcome, std::size_t> counts;
  std::size_t green = 0;
  for (const Entry& e : entries) {
    const Json sum = ReadJson(e.run_dir / "summary.json");
    const bool judged = sum.is_object() && e.message.empty() && e.outcome != Outcome::kSkipped;
    suites.push_back(judged ? ScenarioSuite(e.stem, sum, e.run_dir, out_dir)
                            : NotRunSuite(e.stem, e.outcome, e.message, e.run_dir));
    const bool ok = OutcomeIsGreen(e.outcome);
    green += ok;
    ++counts[e.outcome];
    std::string failing;
    if (judged && sum.contains("failing"))
      for (const auto& f : sum["failing"])
        if (f.is_string()) failing += (failing.empty() ? "" : ", ") + f.get<std::string>();
    if (!e.message.empty()) failing = e.message;
    index.push_back({e.stem, ok, e.run_dir / "report.html", failing, ConsoleWord(e.outcome)});
    if (judged) coverage_runs.push_back({e.stem, ok, FaultKinds(sum)});
    std::error_code ec;
    const fs::path rel = fs::relative(e.run_dir, out_dir, ec);
    list.push_back({{"scenario", e.stem},
                    {"file", e.file.string()},
                    {"outcome", OutcomeName(e.outcome)},
                    {"passed", ok},
                    {"message", e.message},
                    {"tags", e.tags},
                    {"dir", (ec || rel.empty() ? e.run_dir : rel).string()}});
  }
  const FaultCoverage coverage = ComputeFaultCoverage(coverage_runs);
  for (const std::string& l : coverage.lines) std::printf("%s\n", l.c_str());
  bool written = true;
  try {
    const fs::path page = report::WriteIndex(index, out_dir / "index.html", title);
    std::printf("reports: %s\n", page.c_str());
    WriteJUnit(out_dir / "junit.xml", suites);
    Json by_outcome = Json::object();
    for (Outcome o : kOrder) by_outcome[OutcomeName(o)] = counts[o];
    Json sum{{"passed", green == entries.size()}, {"counts", by_outcome}};
    for (const auto& [k, v] : extra.items()) sum[k] = v;
    sum["scenarios"] = list;
    sum["wall_time_s"] = wall_s;
    if (coverage.any) sum["fault_coverage"] = coverage.table;
    file::WriteFileAtomically(out_dir / "summary.json", sum.dump(2, ' ', false, Json::error_handler_t::replace) + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-rig: %s\n", e.what());
    written = false;
    std::error_code rm;
    for (const std::string& f : TestOutputFiles()) fs::remove(out_dir / f, rm);
  }
  std::string tally;
  for (Outcome o : kOrder)
    if (counts[o] > 0) tally += (tally.empty() ? "" : ", ") + std::to_string(counts[o]) + " " + OutcomeName(o);
  std::printf("%zu of %zu scenarios green (%s) in %.0f s; JUnit: %s\n", green, entries.size(),
              tally.empty() ? "none run" : tally.c_str(), wall_s, (out_dir / "junit.xml").c_str());
  return written && green == entries.size() ? 0 : 1;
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
  // The selection: every file is read first, for its tags and timeout. One that cannot be read
  // stays selected by its name (so that it is reported, as an error) whatever the tags ask.
  const config::Criteria crit = config::DefaultCriteria(config::DefaultParams());
  std::vector<Entry> entries;
  std::size_t matching = 0;
  for (const fs::path& f : files) {
    Entry e;
    e.stem = f.stem().string();
    e.file = f;
    e.run_dir = fs::absolute(fs::path(a.out_dir) / e.stem);
    try {
      const config::Scenario s = config::LoadScenario(f.string(), crit);
      e.tags = s.tags;
      e.timeout_s = s.timeout_s;
    } catch (const std::exception& x) {
      e.parse_error = x.what();
    }
    const bool match = e.parse_error.empty() ? Matches(a.selection, e.stem, e.tags)
                                             : Matches(Selection{a.selection.filters, {}, {}, 1, 1}, e.stem, {});
    if (!match) continue;
    if (InShard(a.selection, matching++)) entries.push_back(std::move(e));
  }
  // No scenario matching is a mistake; a shard left empty by a small folder is not (its report
  // is empty and green, and hil-rig merge takes it).
  if (matching == 0) {
    std::fprintf(stderr, "hil-rig test: %s: no scenario is selected (%zu files, none matches the filters and tags)\n",
                 a.dir.c_str(), files.size());
    return 2;
  }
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
  const long long span = kDomainsPerScenario * static_cast<long long>(entries.size());
  if (a.domain_base >= 0 && a.domain_base + span - 1 > kMaxDomain) {
    std::fprintf(stderr,
                 "hil-rig test: --domain-base: %d with %zu scenarios (two domains each) gives domains up to %lld; "
                 "expected a base of at most %lld (domains 0..%d)\n",
                 a.domain_base, entries.size(), a.domain_base + span - 1, kMaxDomain - span + 1, kMaxDomain);
    return 2;
  }
  std::printf("%zu of %zu scenarios from %s", entries.size(), files.size(), a.dir.c_str());
  if (a.selection.shard_count > 1)
    std::printf(" (shard %d of %d of the %zu selected)", a.selection.shard_index, a.selection.shard_count, matching);
  std::printf(", %u at a time; output in %s\n", jobs, a.out_dir.c_str());

  struct Slot {
    std::size_t index;
    unsigned cpu_slot;                      ///< the copy of the rig's lockstep CPUs this run is pinned to (--cpu-slot)
    std::optional<dds::DomainLease> lease;  ///< the run's two domains, held here while it runs (no --domain-base)
    std::optional<ChildProcess> proc;
    std::optional<time::Deadline> deadline;  ///< its wall-time limit, if it has one
  };
  std::vector<bool> cpu_slot_busy(jobs, false);
  std::list<Slot> running;  // erased from the middle; ChildProcess does not move-assign
  std::size_t next = 0;
  std::string first_red;  ///< the first scenario that was not green (--fail-fast)
  const time::MonotonicClock mono;
  const time::Stopwatch since_start(mono);
  while ((next < entries.size() && first_red.empty()) || !running.empty()) {
    while (next < entries.size() && first_red.empty() && running.size() < jobs) {
      Entry& e = entries[next];
      fs::create_directories(e.run_dir);
      // An earlier test's files: this run's log starts empty, and no stale verdict is read as its.
      std::error_code old;
      for (const char* f : {"hil-rig.log", "summary.json", "junit.xml"}) fs::remove(e.run_dir / f, old);
      if (!e.parse_error.empty()) {
        e.outcome = Outcome::kError;
        e.message = e.parse_error;
        std::printf("  %-8s %-32s %s\n", ConsoleWord(e.outcome), e.stem.c_str(), e.message.c_str());
        if (a.fail_fast) first_red = e.stem;
        ++next;
        continue;
      }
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
        } catch (const std::exception& x) {
          std::fprintf(stderr, "hil-rig test: no DDS domain for %s: %s\n", e.stem.c_str(), x.what());
          return 2;
        }
      }
      const int domain = lease ? lease->first() : a.domain_base + kDomainsPerScenario * static_cast<int>(next);
      std::vector<std::string> argv{self,
                                    "run",
                                    e.file.string(),
                                    "--out",
                                    e.run_dir.string(),
                                    "--domain",
                                    std::to_string(domain),
                                    "--no-progress",
                                    "--cpu-slot",
                                    std::to_string(cpu_slot)};
      if (!a.rig_file.empty()) argv.insert(argv.end(), {"--rig", a.rig_file});
      if (!a.mode.empty()) argv.insert(argv.end(), {"--mode", a.mode});
      Slot s{next, cpu_slot, std::move(lease), std::nullopt, std::nullopt};
      const double limit = e.timeout_s > 0.0 ? e.timeout_s : a.timeout_s;
      if (limit > 0.0) s.deadline.emplace(mono, time::FromSeconds(limit));
      s.proc.emplace(argv, (e.run_dir / "hil-rig.log").string());
      std::printf("  started %-32s (domain %d)\n", e.stem.c_str(), domain);
      std::fflush(stdout);
      running.push_back(std::move(s));
      ++next;
    }
    for (auto it = running.begin(); it != running.end();) {
      Entry& e = entries[it->index];
      std::optional<ExitStatus> st = it->proc->Poll();
      bool timed_out = false;
      if (!st && it->deadline && it->deadline->Expired()) {
        st = it->proc->Stop(kStopGrace);
        timed_out = true;
      }
      if (!st) {
        ++it;
        continue;
      }
      cpu_slot_busy[it->cpu_slot] = false;
      Judge(e, *st);
      if (timed_out) {
        e.outcome = Outcome::kError;
        e.message = "timed out after " + FormatG(e.timeout_s > 0.0 ? e.timeout_s : a.timeout_s) +
                    " s of wall time (stopped: " + st->ToString() + ")";
      }
      std::printf("  %-8s %-32s\n", ConsoleWord(e.outcome), e.stem.c_str());
      if (!OutcomeIsGreen(e.outcome)) {
        std::fputs(ConsoleDetail(e).c_str(), stdout);
        if (a.fail_fast && first_red.empty()) first_red = e.stem;
      }
      std::fflush(stdout);
      it = running.erase(it);
    }
    std::this_thread::sleep_for(kPollPeriod);  // polling children's exit
  }
  for (std::size_t i = next; i < entries.size(); ++i) {
    entries[i].outcome = Outcome::kSkipped;
    entries[i].message = "not run: --fail-fast after " + first_red + " was not green";
    std::printf("  %-8s %-32s %s\n", ConsoleWord(Outcome::kSkipped), entries[i].stem.c_str(),
                entries[i].message.c_str());
  }
  Json extra = Json::object();
  extra["shard"] = {{"index", a.selection.shard_index}, {"count", a.selection.shard_count}};
  extra["selection"] = {{"dir", a.dir},
                        {"filters", a.selection.filters},
                        {"tags", a.selection.tags},
                        {"exclude_tags", a.selection.exclude_tags},
                        {"matching", matching}};
  return WriteAggregate(a.out_dir, entries, "hil-rig test " + a.dir, extra, since_start.ElapsedSeconds());
}

int RunMergeCommand(const MergeArgs& a) {
  // Every shard's summary.json, checked: one test's shards (the same count, each index once),
  // every scenario in one shard only.
  std::vector<Entry> entries;
  std::set<std::string> names;
  std::map<int, std::string> shards;
  int count = 0;
  double wall = 0.0;
  for (const std::string& dir : a.shard_dirs) {
    const fs::path file = fs::path(dir) / "summary.json";
    const Json sum = ReadJson(file);
    if (!sum.is_object() || !sum.contains("scenarios") || !sum["scenarios"].is_array()) {
      std::fprintf(stderr, "hil-rig merge: %s: not the summary.json of a hil-rig test (missing or malformed)\n",
                   file.c_str());
      return 2;
    }
    try {
      const Json shard = sum.value("shard", Json{{"index", 1}, {"count", 1}});
      const int index = shard.value("index", 1), n = shard.value("count", 1);
      if (count == 0) count = n;
      if (n != count) {
        std::fprintf(stderr, "hil-rig merge: %s: shard %d of %d, but %s is of %d shards; expected one test's shards\n",
                     file.c_str(), index, n, shards.begin()->second.c_str(), count);
        return 2;
      }
      if (!shards.emplace(index, dir).second) {
        std::fprintf(stderr, "hil-rig merge: %s and %s are both shard %d of %d; expected each shard once\n",
                     shards[index].c_str(), dir.c_str(), index, n);
        return 2;
      }
      wall = std::max(wall, sum.value("wall_time_s", 0.0));
      for (const Json& s : sum["scenarios"]) {
        Entry e;
        e.stem = s.value("scenario", "");
        e.file = s.value("file", "");
        const fs::path d = s.value("dir", e.stem);
        e.run_dir = fs::absolute(d.is_absolute() ? d : fs::path(dir) / d);
        e.message = s.value("message", "");
        const std::optional<Outcome> o = ParseOutcome(s.value("outcome", ""));
        if (e.stem.empty() || !o) {
          std::fprintf(stderr, "hil-rig merge: %s: a scenario without a name or an outcome: %s\n", file.c_str(),
                       s.dump().c_str());
          return 2;
        }
        e.outcome = *o;
        if (s.contains("tags") && s["tags"].is_array())
          for (const Json& t : s["tags"])
            if (t.is_string()) e.tags.push_back(t.get<std::string>());
        if (!names.insert(e.stem).second) {
          std::fprintf(stderr, "hil-rig merge: scenario %s is in more than one shard (again in %s)\n", e.stem.c_str(),
                       dir.c_str());
          return 2;
        }
        entries.push_back(std::move(e));
      }
    } catch (const Json::exception& x) {
      std::fprintf(stderr, "hil-rig merge: %s: malformed (%s); expected the summary.json of a hil-rig test\n",
                   file.c_str(), x.what());
      return 2;
    }
  }
  std::string missing;
  for (int i = 1; i <= count; ++i)
    if (!shards.count(i)) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
  if (!missing.empty()) {
    std::fprintf(stderr, "hil-rig merge: shard %s of %d not given; expected all %d shards' output folders\n",
                 missing.c_str(), count, count);
    return 2;
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& x, const Entry& y) { return x.stem < y.stem; });
  try {
    PrepareOutputFolder(a.out_dir, TestOutputFiles(), /*logs=*/false);
  } catch (const OutputError& e) {
    std::fprintf(stderr, "hil-rig merge: --out: %s\n", e.what());
    return 2;
  }
  std::printf("%zu scenarios from %d shards; output in %s\n", entries.size(), count, a.out_dir.c_str());
  for (const Entry& e : entries)
    std::printf("  %-8s %-32s %s\n", ConsoleWord(e.outcome), e.stem.c_str(), e.message.c_str());
  Json extra = Json::object();
  extra["merged_shards"] = a.shard_dirs;
  return WriteAggregate(a.out_dir, entries, "hil-rig merge of " + std::to_string(count) + " shards", extra, wall);
}

}  // namespace hil::rig
