#include "rig/launch/outcome.hpp"

#include <fnmatch.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <deque>
#include <fstream>
#include <map>

#include "config/fault_plan.hpp"
#include "rig/launch/format.hpp"

namespace hil::rig {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

constexpr std::size_t kLogTailLines = 20;  ///< lines of each log a failed suite's output quotes

std::string Number(const Json& v) { return v.is_number() ? FormatG(v.get<double>()) : v.dump(); }

std::string String(const Json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string();
}

double Num(const Json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>() : 0.0;
}

bool Flag(const Json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_boolean() && j[key].get<bool>();
}

const Json& Field(const Json& j, const char* key) {
  static const Json kNull;
  return j.is_object() && j.contains(key) ? j[key] : kNull;
}

std::string Relative(const fs::path& file, const fs::path& from) {
  std::error_code ec;
  const fs::path r = fs::relative(file, from, ec);
  return ec || r.empty() ? file.string() : r.string();
}

}  // namespace

const char* OutcomeName(Outcome o) {
  switch (o) {
    case Outcome::kPassed:
      return "passed";
    case Outcome::kFailed:
      return "failed";
    case Outcome::kError:
      return "error";
    case Outcome::kExpectedFailure:
      return "expected_failure";
    case Outcome::kUnexpectedPass:
      return "unexpected_pass";
    case Outcome::kSkipped:
      return "skipped";
  }
  return "?";
}

std::optional<Outcome> ParseOutcome(std::string_view name) {
  for (Outcome o : {Outcome::kPassed, Outcome::kFailed, Outcome::kError, Outcome::kExpectedFailure,
                    Outcome::kUnexpectedPass, Outcome::kSkipped})
    if (name == OutcomeName(o)) return o;
  return std::nullopt;
}

bool OutcomeIsGreen(Outcome o) {
  return o == Outcome::kPassed || o == Outcome::kExpectedFailure || o == Outcome::kSkipped;
}

Outcome DecideOutcome(bool criteria_passed, bool run_errors, bool expected_fail) {
  if (run_errors) return Outcome::kError;
  if (expected_fail) return criteria_passed ? Outcome::kUnexpectedPass : Outcome::kExpectedFailure;
  return criteria_passed ? Outcome::kPassed : Outcome::kFailed;
}

std::string Hostname() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0 || name[0] == '\0') return "localhost";
  return name;
}

std::string FileTail(const fs::path& file, std::size_t lines) {
  std::ifstream in(file, std::ios::binary);
  std::deque<std::string> tail;
  for (std::string line; std::getline(in, line);) {
    tail.push_back(std::move(line));
    if (tail.size() > lines) tail.pop_front();
  }
  std::string text;
  for (const std::string& l : tail) text += l + "\n";
  return text;
}

std::string LogTails(const fs::path& run_dir, std::size_t lines) {
  std::vector<fs::path> logs;
  std::error_code ec;
  if (fs::is_regular_file(run_dir / "hil-rig.log", ec)) logs.push_back(run_dir / "hil-rig.log");
  std::vector<fs::path> nodes;
  for (const auto& e : fs::directory_iterator(run_dir / "logs", ec))
    if (e.is_regular_file() && e.path().extension() == ".log") nodes.push_back(e.path());
  std::sort(nodes.begin(), nodes.end());
  logs.insert(logs.end(), nodes.begin(), nodes.end());
  std::string text;
  for (const fs::path& l : logs) {
    const std::string tail = FileTail(l, lines);
    text += "--- " + Relative(l, run_dir) + " (last " + std::to_string(lines) + " lines)\n" +
            (tail.empty() ? "(empty)\n" : tail);
  }
  return text;
}

JUnitSuite ScenarioSuite(const std::string& name, const Json& summary, const fs::path& run_dir,
                         const fs::path& junit_dir) {
  JUnitSuite s;
  s.name = name;
  s.time_s = Num(summary, "wall_time_s");
  s.timestamp = String(Field(summary, "wall"), "started_at");
  s.hostname = String(summary, "hostname");
  const Outcome outcome = ParseOutcome(String(summary, "outcome")).value_or(Outcome::kError);
  const Json& expected = Field(summary, "expected");
  const std::string reason = String(expected, "reason");
  std::string tags;
  if (Field(summary, "tags").is_array())
    for (const Json& t : summary["tags"])
      if (t.is_string()) tags += (tags.empty() ? "" : ",") + t.get<std::string>();
  const auto property = [&](const char* name, const std::string& value) {
    if (!value.empty()) s.properties.emplace_back(name, value);
  };
  property("scenario", String(summary, "scenario"));
  property("file", String(summary, "scenario_file"));
  if (Field(summary, "seed").is_number()) property("seed", summary["seed"].dump());
  property("mode", String(summary, "mode"));
  property("version", String(summary, "version"));
  property("commit", String(summary, "commit"));
  property("params_sha256", String(summary, "params_sha256"));
  property("scenario_sha256", String(summary, "scenario_sha256"));
  property("tags", tags);
  if (Flag(expected, "fail")) property("expected", "fail: " + reason);
  property("outcome", OutcomeName(outcome));
  std::string links;
  for (const char* f : {"report.html", "recording.mcap", "summary.json"}) {
    std::error_code ec;
    if (!fs::is_regular_file(run_dir / f, ec)) continue;
    const std::string key = fs::path(f).stem().string();  // report, recording, summary
    const std::string rel = Relative(run_dir / f, junit_dir);
    property(key.c_str(), rel);
    links += key + ": " + rel + "\n";
  }

  if (Field(summary, "criteria").is_array())
    for (const Json& c : summary["criteria"]) {
      if (!c.is_object()) continue;
      JUnitCase tc;
      tc.name = String(c, "name");
      const bool evaluated = Flag(c, "evaluated"), passed = Flag(c, "passed");
      const std::string value = Number(Field(c, "value")), limit = Number(Field(c, "limit"));
      const Json& at = Field(c, "at_s");
      const std::string when = at.is_number() && at.get<double>() >= 0.0 ? " at t = " + Number(at) + " s" : "";
      const std::string measured = "value " + value + when + ", limit " + limit + (evaluated ? "" : " (not evaluated)");
      tc.system_out = measured + "\n";
      if (!evaluated || !passed) {
        const std::string why = evaluated ? "value " + value + when + " against limit " + limit
                                          : std::string("not evaluated (not enough data)");
        if (outcome == Outcome::kExpectedFailure) {
          tc.result = JUnitResult::kSkipped;
          tc.message = "expected failure (" + reason + "): " + why;
        } else {
          tc.result = JUnitResult::kFailure;
          tc.type = "criterion";
          tc.message = why;
        }
      }
      s.cases.push_back(tc);
    }

  JUnitCase run;
  run.name = "run";
  run.time_s = s.time_s;
  char facts[160];
  std::snprintf(facts, sizeof facts, "simulated %.1f s in %.1f s of wall time; outcome %s\n",
                Num(summary, "sim_time_s"), s.time_s, OutcomeName(outcome));
  run.system_out = facts;
  std::string errors;
  if (Field(summary, "errors").is_array())
    for (const Json& e : summary["errors"])
      if (e.is_string()) errors += (errors.empty() ? "" : "; ") + e.get<std::string>();
  switch (outcome) {
    case Outcome::kError:
      run.result = JUnitResult::kError;
      run.type = "run";
      run.message = errors.empty() ? std::string("the run could not be judged") : errors;
      run.detail = LogTails(run_dir, kLogTailLines);
      break;
    case Outcome::kUnexpectedPass:
      run.result = JUnitResult::kFailure;
      run.type = "unexpected_pass";
      run.message = "expected to fail (" + reason + "), but every criterion passed";
      break;
    case Outcome::kExpectedFailure:
      run.result = JUnitResult::kSkipped;
      run.message = "expected failure: " + reason;
      break;
    case Outcome::kFailed:
    case Outcome::kPassed:
    case Outcome::kSkipped:
      break;
  }
  s.cases.push_back(run);
  s.system_out = links;
  if (outcome != Outcome::kPassed && outcome != Outcome::kExpectedFailure)
    s.system_out += LogTails(run_dir, kLogTailLines);
  return s;
}

JUnitSuite NotRunSuite(const std::string& name, Outcome outcome, const std::string& message, const fs::path& run_dir) {
  JUnitSuite s;
  s.name = name;
  s.properties.emplace_back("outcome", OutcomeName(outcome));
  JUnitCase run;
  run.name = "run";
  run.message = message;
  if (outcome == Outcome::kSkipped) {
    run.result = JUnitResult::kSkipped;
  } else {
    run.result = JUnitResult::kError;
    run.type = "run";
    run.detail = LogTails(run_dir, kLogTailLines);
    s.system_out = run.detail;
  }
  s.cases.push_back(run);
  return s;
}

bool Matches(const Selection& s, const std::string& stem, const std::vector<std::string>& tags) {
  const auto has = [&](const std::vector<std::string>& wanted) {
    for (const std::string& t : wanted)
      if (std::find(tags.begin(), tags.end(), t) != tags.end()) return true;
    return false;
  };
  if (!s.filters.empty() && std::none_of(s.filters.begin(), s.filters.end(), [&](const std::string& g) {
        return ::fnmatch(g.c_str(), stem.c_str(), 0) == 0;
      }))
    return false;
  if (!s.tags.empty() && !has(s.tags)) return false;
  return !has(s.exclude_tags);
}

bool InShard(const Selection& s, std::size_t i) {
  return s.shard_count <= 1 || static_cast<int>(i % static_cast<std::size_t>(s.shard_count)) == s.shard_index - 1;
}

std::optional<std::pair<int, int>> ParseShard(std::string_view text) {
  const std::size_t slash = text.find('/');
  if (slash == std::string_view::npos) return std::nullopt;
  int i = 0, n = 0;
  const auto whole = [](std::string_view t, int& v) {
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    return !t.empty() && r.ec == std::errc() && r.ptr == t.data() + t.size();
  };
  if (!whole(text.substr(0, slash), i) || !whole(text.substr(slash + 1), n)) return std::nullopt;
  if (n < 1 || n > 1000 || i < 1 || i > n) return std::nullopt;
  return std::make_pair(i, n);
}

std::vector<std::string> FaultKinds(const Json& summary) {
  std::vector<std::string> kinds;
  if (!summary.is_object() || !summary.contains("faults") || !summary["faults"].is_array()) return kinds;
  for (const Json& f : summary["faults"]) kinds.push_back(String(f, "kind"));
  std::sort(kinds.begin(), kinds.end());
  kinds.erase(std::unique(kinds.begin(), kinds.end()), kinds.end());
  return kinds;
}

FaultCoverage ComputeFaultCoverage(const std::vector<CoverageRun>& runs) {
  FaultCoverage c;
  std::map<std::string, std::vector<const CoverageRun*>> covered;
  for (const CoverageRun& r : runs)
    for (const std::string& k : r.kinds) {
      covered[k].push_back(&r);
      c.any = true;
    }
  if (!c.any) return c;
  c.kinds = config::AllFaultKinds().size();
  for (config::FaultKind k : config::AllFaultKinds()) c.exercised += covered.count(std::string(FaultKindName(k)));
  c.lines.push_back("fault coverage: " + std::to_string(c.exercised) + " of " + std::to_string(c.kinds) +
                    " kinds exercised");
  for (config::FaultKind k : config::AllFaultKinds()) {
    const std::string kind(FaultKindName(k));
    Json list = Json::array();
    std::string line;
    for (const CoverageRun* r : covered[kind]) {
      list.push_back({{"scenario", r->scenario}, {"passed", r->green}});
      line += (line.empty() ? "" : ", ") + r->scenario + (r->green ? "" : " (FAILED)");
    }
    c.table[kind] = list;
    char b[64];
    std::snprintf(b, sizeof b, "  %-16s ", kind.c_str());
    c.lines.push_back(b + (line.empty() ? std::string("none") : line));
  }
  return c;
}

}  // namespace hil::rig
