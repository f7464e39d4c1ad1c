// Unit tests of interfaces/file/write_file: a result file is written whole or not at all, and a
// failure (a full disk, a missing folder) names the file and the reason.
#include "interfaces/file/write_file.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace hil::file {
namespace {

namespace fs = std::filesystem;

fs::path Dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path p =
      fs::temp_directory_path() / (std::string("hil_write_file_") + info->name() + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(WriteFileAtomically, WritesTheTextAndLeavesNoTemporaryFile) {
  const fs::path d = Dir();
  WriteFileAtomically(d / "summary.json", "{\"passed\": true}\n");
  EXPECT_EQ(Read(d / "summary.json"), "{\"passed\": true}\n");
  EXPECT_FALSE(fs::exists(d / "summary.json.partial"));
  WriteFileAtomically(d / "summary.json", "{}");  // replaces
  EXPECT_EQ(Read(d / "summary.json"), "{}");
  fs::remove_all(d);
}

// A full disk (the file size limit fails the write with EFBIG as a full disk does with ENOSPC):
// the error names the file and the reason, no partial file is left, an earlier file stays.
TEST(WriteFileAtomically, AFailedWriteNamesTheFileAndLeavesNothingHalfWritten) {
  const fs::path d = Dir();
  WriteFileAtomically(d / "junit.xml", "earlier");
  const std::string big(256 * 1024, 'x');
  auto* old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit old{};
  ::getrlimit(RLIMIT_FSIZE, &old);
  rlimit r = old;
  r.rlim_cur = 64 * 1024;
  ::setrlimit(RLIMIT_FSIZE, &r);
  std::string error;
  try {
    WriteFileAtomically(d / "junit.xml", big);
  } catch (const WriteError& e) {
    error = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_NE(error.find("cannot write '" + (d / "junit.xml").string() + "'"), std::string::npos) << error;
  EXPECT_NE(error.find(std::strerror(EFBIG)), std::string::npos) << error;
  EXPECT_EQ(Read(d / "junit.xml"), "earlier");
  EXPECT_FALSE(fs::exists(d / "junit.xml.partial"));
  fs::remove_all(d);
}

TEST(WriteFileAtomically, AMissingFolderIsNamed) {
  try {
    WriteFileAtomically("/nonexistent/folder/summary.json", "{}");
    FAIL() << "no error";
  } catch (const WriteError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/folder/summary.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::strerror(ENOENT)), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hil::file
