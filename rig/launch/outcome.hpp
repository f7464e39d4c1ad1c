// What became of a scenario's run, as `hil-rig run`, `hil-rig test` and `hil-rig merge` report
// it (docs/operating.md, "Test folders in CI"): its outcome, its JUnit suite built from its
// summary.json, the selection of a folder's scenarios (filters, tags, shards) and the fault
// coverage of a set of runs. Pure functions of their inputs but for the log files a suite
// quotes. Target hil_outcome.
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "rig/launch/junit.hpp"

namespace hil::rig {

/// A run's outcome.
enum class Outcome {
  kPassed,
  kFailed,           ///< a criterion missed its limit
  kError,            ///< the run could not be judged: a node died, a command was refused, a timeout
  kExpectedFailure,  ///< failed, and the scenario says `expected: fail`
  kUnexpectedPass,   ///< passed, but the scenario says `expected: fail`
  kSkipped,          ///< not run (`hil-rig test --fail-fast` after a failure)
};

/// "passed", "failed", "error", "expected_failure", "unexpected_pass", "skipped".
const char* OutcomeName(Outcome o);
/// The outcome of a name of OutcomeName; nullopt for anything else.
std::optional<Outcome> ParseOutcome(std::string_view name);
/// True for the outcomes that leave a test run green: passed, an expected failure, skipped.
bool OutcomeIsGreen(Outcome o);
/// The outcome of a judged run: errors first, then the criteria against what was expected.
Outcome DecideOutcome(bool criteria_passed, bool run_errors, bool expected_fail);

/// This host's name (gethostname), for JUnit's hostname; "localhost" if it has none.
std::string Hostname();

/// The last `lines` lines of `file` ("" if it cannot be read).
std::string FileTail(const std::filesystem::path& file, std::size_t lines);
/// The tails of the run's logs (its hil-rig.log, then logs/*.log by name), each under a
/// "--- NAME (last N lines)" line.
std::string LogTails(const std::filesystem::path& run_dir, std::size_t lines);

/// The JUnit suite `name` (the scenario file's stem) of one scenario's run from its summary.json
/// (`summary`), whose files are in
/// `run_dir`; paths in the suite (the report, the recording) are relative to `junit_dir`, the
/// folder the JUnit file goes to. Each criterion is a case with its measured value in its
/// output; the run is a case too, an error when the run had errors.
JUnitSuite ScenarioSuite(const std::string& name, const nlohmann::ordered_json& summary,
                         const std::filesystem::path& run_dir, const std::filesystem::path& junit_dir);
/// The suite of a scenario without a summary: an error (it did not start, timed out, crashed)
/// or skipped, with `message`, and on error the tails of whatever logs `run_dir` has.
JUnitSuite NotRunSuite(const std::string& name, Outcome outcome, const std::string& message,
                       const std::filesystem::path& run_dir);

/// Which of a folder's scenarios `hil-rig test` runs.
struct Selection {
  std::vector<std::string> filters;       ///< globs on the file's stem (fnmatch); any matches; none: all
  std::vector<std::string> tags;          ///< a scenario needs one of these (none: no need)
  std::vector<std::string> exclude_tags;  ///< a scenario with one of these is left out
  int shard_index = 1, shard_count = 1;   ///< this shard, 1..shard_count
};
/// True if a scenario named `stem` with `tags` passes the filters and the tags (not the shard).
bool Matches(const Selection& s, const std::string& stem, const std::vector<std::string>& tags);
/// True if the `i`-th (0-based) of the selected scenarios, sorted by file name, is in the shard:
/// i mod shard_count == shard_index - 1 (every scenario in exactly one shard).
bool InShard(const Selection& s, std::size_t i);
/// "I/N" with 1 <= I <= N <= 1000; nullopt for anything else.
std::optional<std::pair<int, int>> ParseShard(std::string_view text);

/// One run for the fault coverage: its scenario, whether it passed (green), its faults' kinds.
struct CoverageRun {
  std::string scenario;
  bool green = false;
  std::vector<std::string> kinds;
};
/// The fault coverage of a set of runs: for each fault kind of docs/scenarios.md, the runs whose
/// plan has it. `table` maps kind -> [{scenario, passed}], `lines` the printed table.
struct FaultCoverage {
  bool any = false;  ///< some run had faults
  std::size_t exercised = 0, kinds = 0;
  nlohmann::ordered_json table = nlohmann::ordered_json::object();
  std::vector<std::string> lines;
};
FaultCoverage ComputeFaultCoverage(const std::vector<CoverageRun>& runs);
/// The kinds of the faults of a run's summary.json ("faults"[].kind), sorted, each once.
std::vector<std::string> FaultKinds(const nlohmann::ordered_json& summary);

}  // namespace hil::rig
