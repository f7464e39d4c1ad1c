// Unit tests of the node shells' common command line (interfaces/node/node.hpp): a number
// option refuses what is not a finite number in its range, naming the value; the choices of an
// option are listed readably; --version names the binary, the version and the commit.
#include "interfaces/node/node.hpp"

#include "interfaces/node/build_info.hpp"

#include <gtest/gtest.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <string>
#include <vector>

namespace hil::node {
namespace {

// Parses "--x VALUE" with NumberIn(lo, hi); the error text, empty if accepted.
std::string Parse(const std::string& value, double lo = 0.0, double hi = 60.0) {
  CLI::App app{"t"};
  double x = 0;
  app.add_option("--x", x)->check(NumberIn(lo, hi, "seconds in [0, 60]"));
  std::vector<std::string> args{value, "--x"};  // CLI11 takes them last-first
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return {};
}

TEST(NodeOptions, NumberInRefusesNanAndTheInfinitiesThatCliRangeLetsThrough) {
  for (const char* v : {"nan", "NaN", "-nan", "inf", "-inf", "infinity", "1e400"}) {
    const std::string e = Parse(v);
    EXPECT_NE(e.find(std::string("'") + v + "'"), std::string::npos) << v << ": " << e;
    EXPECT_NE(e.find("expected seconds in [0, 60]"), std::string::npos) << v << ": " << e;
  }
  // What CLI::Range lets through: a comparison with NaN is false both ways.
  CLI::App app{"t"};
  double x = 0;
  app.add_option("--x", x)->check(CLI::Range(0.0, 60.0));
  std::vector<std::string> args{"nan", "--x"};
  EXPECT_NO_THROW(app.parse(args));
}

TEST(NodeOptions, NumberInRefusesTextAndTrailingCharactersAndOutOfRange) {
  EXPECT_NE(Parse("soon").find("is not a number"), std::string::npos);
  EXPECT_NE(Parse("5x").find("is not a number"), std::string::npos);
  EXPECT_NE(Parse("").find("is not a number"), std::string::npos);
  EXPECT_NE(Parse("60.5").find("is out of range"), std::string::npos);
  EXPECT_NE(Parse("-0.1").find("is out of range"), std::string::npos);
  EXPECT_EQ(Parse("0"), "");
  EXPECT_EQ(Parse("60"), "");
  EXPECT_EQ(Parse("1.5e1"), "");
}

// The common options' help and their errors are printable text (the mode's help once showed
// its enum values as raw bytes 0x01 and NUL).
TEST(NodeOptions, HelpAndModeErrorArePrintable) {
  CLI::App app{"t", "t"};
  NodeOptions o;
  AddCommonOptions(app, o, "t", true);
  const std::string help = app.help();
  for (const char c : help) EXPECT_TRUE(c == '\n' || static_cast<unsigned char>(c) >= 0x20) << static_cast<int>(c);
  EXPECT_NE(help.find("--mode TEXT:{realtime, lockstep}=realtime"), std::string::npos) << help;

  std::vector<std::string> args{"bogus", "--mode"};
  try {
    app.parse(args);
    ADD_FAILURE() << "--mode bogus was accepted";
  } catch (const CLI::ParseError& e) {
    EXPECT_EQ(std::string(e.what()), "--mode: value 'bogus' is not one of {realtime, lockstep}");
  }
  CLI::App app2{"t", "t"};
  NodeOptions o2;
  AddCommonOptions(app2, o2, "t", true);
  std::vector<std::string> lock{"udp://127.0.0.1:1:2", "--can", "LockStep", "--mode"};
  app2.parse(lock);
  EXPECT_EQ(o2.mode, Mode::kLockstep);
}

// Every choice option's help lists its choices as "{a, b}": no CLI11 transformer text
// ("ENUM:value in {lockstep->,realtime-> } OR {, }") and no "->".
TEST(NodeOptions, HelpListsEveryChoiceReadably) {
  CLI::App app{"t", "t"};
  NodeOptions o;
  AddCommonOptions(app, o, "t", true);
  const std::string help = app.help();
  EXPECT_EQ(help.find("->"), std::string::npos) << help;
  EXPECT_EQ(help.find("ENUM"), std::string::npos) << help;
  EXPECT_EQ(help.find(" OR "), std::string::npos) << help;
  EXPECT_NE(help.find("{realtime, lockstep}"), std::string::npos) << help;
  EXPECT_NE(help.find("{trace, debug, info, warn, error}"), std::string::npos) << help;
}

TEST(NodeOptions, OneOfTakesAChoiceInAnyCaseOnlyIfAskedAndNamesTheChoices) {
  CLI::App app{"t"};
  std::string exact, any;
  app.add_option("--exact", exact)->check(OneOf({"on", "off"}));
  app.add_option("--any", any)->transform(OneOf({"on", "off"}, true));
  std::vector<std::string> ok{"OFF", "--any", "on", "--exact"};
  app.parse(ok);
  EXPECT_EQ(exact, "on");
  EXPECT_EQ(any, "off") << "the value becomes the choice as spelled";
  std::vector<std::string> bad{"ON", "--exact"};
  try {
    app.parse(bad);
    ADD_FAILURE() << "--exact ON was accepted";
  } catch (const CLI::ParseError& e) {
    EXPECT_EQ(std::string(e.what()), "--exact: value 'ON' is not one of {on, off}");
  }
}

// --version prints "<binary> <version> (<commit>)" on stdout and RunMain returns 0 without
// running the node's body, even when a required option (--can) is missing.
TEST(NodeOptions, VersionNamesTheBinaryVersionAndCommitAndExitsZero) {
  const std::string version = build::Version(), commit = build::Commit();
  EXPECT_FALSE(version.empty());
  EXPECT_EQ(std::count(version.begin(), version.end(), '.'), 2) << version;
  // 12 hex digits, "-dirty" after them when the tree had changes, or "unknown" outside git.
  const std::string hex = commit.substr(0, commit.find('-'));
  if (commit != "unknown") {
    EXPECT_EQ(hex.size(), 12u) << commit;
    EXPECT_EQ(hex.find_first_not_of("0123456789abcdef"), std::string::npos) << commit;
    EXPECT_TRUE(commit.size() == 12 || commit.substr(12) == "-dirty") << commit;
  }
  EXPECT_EQ(VersionLine("hil-x"), "hil-x " + version + " (" + commit + ")");

  CLI::App app{"t", "hil-test-node"};
  NodeOptions o;
  AddCommonOptions(app, o, "hil-test-node", true);
  std::string arg0 = "hil-test-node", arg1 = "--version";
  char* argv[] = {arg0.data(), arg1.data(), nullptr};
  bool ran = false;
  testing::internal::CaptureStdout();
  const int rc = RunMain(app, 2, argv, [&] {
    ran = true;
    return 1;
  });
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_EQ(rc, 0);
  EXPECT_FALSE(ran);
  EXPECT_EQ(out, "hil-test-node " + version + " (" + commit + ")\n");
}

}  // namespace
}  // namespace hil::node
