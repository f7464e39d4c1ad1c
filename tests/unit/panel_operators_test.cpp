// The panel's operators (rig/web/operators.hpp): the operators file in YAML and JSON, tokens and
// digests, the match of an offered token, and every malformed file refused naming the file, the
// key, the value (never a token's) and what was expected.
#include "rig/web/operators.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace hil::web {
namespace {

constexpr char kFile[] = "ops.yaml";

/// The error ParseOperators gives for `text` ("" if it takes it).
std::string ErrorOf(const std::string& text) {
  try {
    ParseOperators(text, kFile);
  } catch (const OperatorsFileError& e) {
    return e.what();
  }
  return "";
}

TEST(PanelOperators, Sha256OfAKnownText) {
  // sha256sum of "abc" (FIPS 180-2, appendix B.1).
  EXPECT_EQ(DigestHex(Sha256("abc")), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(PanelOperators, ReadsTokensAndDigestsInYamlAndJson) {
  const std::string yaml =
      "operators:\n"
      "  alice: {token_sha256: " +
      DigestHex(Sha256("alice-token-0123456789")) +
      "}\n"
      "  bob:\n"
      "    token: bob-token-0123456789\n";
  const std::vector<Operator> ops = ParseOperators(yaml, kFile);
  ASSERT_EQ(ops.size(), 2u);
  EXPECT_EQ(ops[0].name, "alice");
  EXPECT_EQ(ops[1].name, "bob");
  ASSERT_NE(MatchOperator(ops, "alice-token-0123456789"), nullptr);
  EXPECT_EQ(MatchOperator(ops, "alice-token-0123456789")->name, "alice");
  EXPECT_EQ(MatchOperator(ops, "bob-token-0123456789")->name, "bob");
  EXPECT_EQ(MatchOperator(ops, "bob-token-012345678"), nullptr);
  EXPECT_EQ(MatchOperator(ops, ""), nullptr);
  EXPECT_EQ(MatchOperator(ops, DigestHex(Sha256("alice-token-0123456789"))), nullptr);  // the digest is no token
  EXPECT_EQ(MatchOperator(ops, std::string(kMaxOperatorTokenBytes + 1, 'a')), nullptr);
  const std::vector<Operator> json =
      ParseOperators(R"({"operators": {"carol": {"token": "carol-token-0123456789"}}})", "ops.json");
  ASSERT_EQ(json.size(), 1u);
  EXPECT_EQ(MatchOperator(json, "carol-token-0123456789")->name, "carol");
}

TEST(PanelOperators, LoadsAFileAndNamesOneItCannotRead) {
  const std::filesystem::path f =
      std::filesystem::temp_directory_path() / ("operators_test_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(f) << "operators:\n  dave: {token: dave-token-0123456789}\n";
  EXPECT_EQ(LoadOperators(f).at(0).name, "dave");
  std::filesystem::remove(f);
  try {
    LoadOperators(f);
    FAIL() << "a missing file was taken";
  } catch (const OperatorsFileError& e) {
    EXPECT_NE(std::string(e.what()).find(f.string() + ": cannot be read"), std::string::npos) << e.what();
  }
}

TEST(PanelOperators, NamesAreShortAndPlain) {
  EXPECT_TRUE(ValidOperatorName("alice"));
  EXPECT_TRUE(ValidOperatorName("A.b_c-9"));
  EXPECT_TRUE(ValidOperatorName(std::string(kMaxOperatorNameBytes, 'a')));
  EXPECT_FALSE(ValidOperatorName(std::string(kMaxOperatorNameBytes + 1, 'a')));
  EXPECT_FALSE(ValidOperatorName(""));
  EXPECT_FALSE(ValidOperatorName("al ice"));
  EXPECT_FALSE(ValidOperatorName("alice/c1"));
  EXPECT_FALSE(ValidOperatorName("\xc3\xa9"));
}

// Each malformed file is refused with the file, the key and what was expected; a token's text
// never appears in the message.
TEST(PanelOperators, RefusesEveryMalformedFileNamingTheKey) {
  const std::string good = DigestHex(Sha256("x-token-0123456789"));
  struct Case {
    std::string text, want;
  };
  const Case cases[] = {
      {"operators: [", "ops.yaml: not YAML or JSON"},
      {"- alice", "ops.yaml: (top level): a list: expected a mapping with the key 'operators'"},
      {"users: {}", "ops.yaml: users: unknown key: expected only 'operators'"},
      {"operators: {}", "ops.yaml: operators: a mapping: expected a mapping of operator names"},
      {"operators: alice", "ops.yaml: operators: 'alice': expected a mapping of operator names"},
      {"operators: {al ice: {token: abcdefghijklmnop}}",
       "ops.yaml: operators.al ice: 'al ice' is not an operator name: expected 1 to 32 of A-Z a-z 0-9 _ . -"},
      {"operators: {alice: abcdefghijklmnop}",
       "ops.yaml: operators.alice: 'abcdefghijklmnop': expected {token: ...} or {token_sha256: ...}"},
      {"operators: {alice: {token: short}}",
       "ops.yaml: operators.alice.token: a token of 5 bytes (not shown): expected 16 to 128 bytes"},
      {"operators: {alice: {token: [a]}}", "ops.yaml: operators.alice.token: a list: expected a string"},
      {"operators: {alice: {token_sha256: abc}}",
       "ops.yaml: operators.alice.token_sha256: 'abc': expected 64 hex digits (sha256sum of the token)"},
      {"operators: {alice: {token_sha256: " + std::string(63, 'a') + "g}}",
       "operators.alice.token_sha256: '" + std::string(40, 'a') + "...': expected 64 hex digits"},
      {"operators: {alice: {password: abcdefghijklmnop}}",
       "ops.yaml: operators.alice.password: unknown key: expected 'token' or 'token_sha256'"},
      {"operators: {alice: {}}", "ops.yaml: operators.alice: expected exactly one of 'token' and 'token_sha256'"},
      {"operators: {alice: {token: abcdefghijklmnop, token_sha256: " + good + "}}",
       "ops.yaml: operators.alice: expected exactly one of 'token' and 'token_sha256'"},
      {"operators: {alice: {token: x-token-0123456789}, bob: {token_sha256: " + good + "}}",
       "ops.yaml: operators.bob: the same token as 'alice': expected a token of its own for each operator"},
  };
  for (const Case& c : cases) {
    const std::string e = ErrorOf(c.text);
    EXPECT_NE(e.find(c.want), std::string::npos) << "file: " << c.text << "\nerror: " << e;
  }
  EXPECT_EQ(ErrorOf("operators: {alice: {token: short}}").find("short"), std::string::npos);  // no secret shown
  std::string many = "operators:\n";
  for (std::size_t i = 0; i <= kMaxOperators; ++i)
    many += "  op" + std::to_string(i) + ": {token: token-of-op-" + std::to_string(i) + "-0123456}\n";
  EXPECT_NE(ErrorOf(many).find("ops.yaml: operators: 65 operators: expected at most 64"), std::string::npos)
      << ErrorOf(many);
}

}  // namespace
}  // namespace hil::web
