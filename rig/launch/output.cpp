#include "rig/launch/output.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

namespace hil::rig {

namespace fs = std::filesystem;

const std::vector<std::string>& RunOutputFiles() {
  static const std::vector<std::string> files{"summary.json",
                                              "junit.xml",
                                              "report.html",
                                              "depth.png",
                                              "attitude.png",
                                              "winch_speeds.png",
                                              "sync_errors.png",
                                              "attitude.csv",
                                              "series.csv",
                                              "recording.mcap",
                                              "recording.mcap.counts.json",
                                              "can.log",
                                              "scenario.yaml",
                                              "commands.txt",
                                              "panel.json"};
  return files;
}

const std::vector<std::string>& TestOutputFiles() {
  static const std::vector<std::string> files{"summary.json", "junit.xml", "index.html"};
  return files;
}

namespace {
[[noreturn]] void Fail(const std::string& what, const fs::path& p, int err) {
  throw OutputError(what + " '" + p.string() + "': " + std::generic_category().message(err));
}
}  // namespace

void PrepareOutputFolder(const fs::path& dir, const std::vector<std::string>& files, bool logs) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw OutputError("output folder '" + dir.string() + "' is not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create the output folder '" + dir.string() + "': " + ec.message());
  if (::access(dir.c_str(), W_OK | X_OK) != 0) Fail("cannot write into the output folder", dir, errno);
  const auto remove = [](const fs::path& p) {
    std::error_code e;
    fs::remove(p, e);
    if (e && e != std::errc::no_such_file_or_directory) Fail("cannot remove an earlier run's", p, e.value());
  };
  for (const std::string& f : files) {
    remove(dir / f);
    remove(dir / (f + ".partial"));  // a write cut short by a kill (interfaces/file/write_file.hpp)
  }
  if (logs && fs::is_directory(dir / "logs", ec))
    for (const auto& e : fs::directory_iterator(dir / "logs", ec))
      if (e.path().extension() == ".log") remove(e.path());
}

}  // namespace hil::rig
