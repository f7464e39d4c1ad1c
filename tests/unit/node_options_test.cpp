// Unit tests of the node shells' common command line (interfaces/node/node.hpp): a number
// option refuses what is not a finite number in its range, naming the value.
#include "interfaces/node/node.hpp"

#include <gtest/gtest.h>
#include <CLI/CLI.hpp>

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
  EXPECT_NE(help.find("--mode TEXT:{realtime,lockstep}=realtime"), std::string::npos) << help;

  std::vector<std::string> args{"bogus", "--mode"};
  try {
    app.parse(args);
    ADD_FAILURE() << "--mode bogus was accepted";
  } catch (const CLI::ParseError& e) {
    EXPECT_EQ(std::string(e.what()), "--mode: bogus not in {realtime,lockstep}");
  }
  CLI::App app2{"t", "t"};
  NodeOptions o2;
  AddCommonOptions(app2, o2, "t", true);
  std::vector<std::string> lock{"udp://127.0.0.1:1:2", "--can", "LockStep", "--mode"};
  app2.parse(lock);
  EXPECT_EQ(o2.mode, Mode::kLockstep);
}

}  // namespace
}  // namespace hil::node
