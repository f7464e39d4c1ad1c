// Writing the files a run's verdict depends on (summary, JUnit, report): whole or not at all,
// and a failure (a full disk above all) named with the file and the system's reason instead of
// passing silently.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace hil::file {

/// A file could not be written; what() names the path and the reason, e.g. "cannot write
/// 'out/summary.json': No space left on device".
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Writes `text` to `path` whole or not at all: into "<path>.partial", flushed to the disk
/// (fsync), then renamed over `path`. Throws WriteError naming `path` and the reason, leaving
/// neither a partial file nor the temporary one behind (an existing `path` is left as it was).
void WriteFileAtomically(const std::filesystem::path& path, std::string_view text);

}  // namespace hil::file
