// The output folder of `hil-rig run` and `hil-rig test`: the files a run writes there, cleared
// before the run starts (so that a folder never shows a result that is not its run's), and
// written whole or not at all (interfaces/file/write_file.hpp: a result that could not be
// written fails the run).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hil::rig {

/// The output folder cannot hold the run's results; what() names the folder and the reason.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The files (relative to the output folder) that `hil-rig run` and the nodes of the built-in
/// rig file write: the verdict (summary.json, junit.xml), the report and its figures, the
/// recording, the time series, the CAN log, the scenario and command lines, the panel file.
const std::vector<std::string>& RunOutputFiles();

/// The files `hil-rig test` writes beside the runs' folders (the aggregate verdict and index).
const std::vector<std::string>& TestOutputFiles();

/// Makes `dir` an empty-of-results output folder: creates it (and its parents) if missing and
/// removes every one of `files` (and `logs/*.log` if `logs` is true) left in it by an earlier
/// run. Throws OutputError if it cannot: `dir` is a file, not writable, or a removal failed.
void PrepareOutputFolder(const std::filesystem::path& dir, const std::vector<std::string>& files, bool logs);

}  // namespace hil::rig
