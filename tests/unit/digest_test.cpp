// interfaces/file/digest.hpp: SHA-256 as 64 hex digits (FIPS 180-2's test vectors), and a file
// read whole, or an error naming it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "interfaces/file/digest.hpp"

namespace hil::file {
namespace {

TEST(Sha256Hex, MatchesTheStandardsTestVectors) {
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_NE(Sha256Hex("abc"), Sha256Hex("abd"));
}

TEST(ReadWholeFile, ReadsEveryByteAndNamesAMissingFile) {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("hil_digest_test_" + std::to_string(::getpid()));
  const std::string content("a\0b\nc", 5);
  std::ofstream(p, std::ios::binary) << content;
  EXPECT_EQ(ReadWholeFile(p.string()), content);
  std::filesystem::remove(p);
  try {
    (void)ReadWholeFile(p.string());
    ADD_FAILURE() << "no error for a missing file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hil::file
