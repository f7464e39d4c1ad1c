// The panel's operators (docs/operating.md, "The panel"): who may command, each with a token
// of their own, from hil-monitor's --operators file and its --token. A token is kept only as its
// SHA-256 digest; an offered token is hashed once and compared with every operator's digest in
// constant time, so neither the time nor the answer says which operator came closest.
//
// The operators file (YAML; JSON is YAML too):
//
//   operators:
//     alice: {token_sha256: 965b04f03a8200d4bff70f6df635c1d4d3e9c9a1d164d415efc95b9304bfbaf2}
//     bob: {token: a-token-of-16-bytes-or-more}
//
// Each name is 1-32 of [A-Za-z0-9_.-] (it becomes part of the commands' issuer); each operator
// has exactly one of `token` (16-128 bytes) or `token_sha256` (64 hex digits, the digest of the
// token); no two operators share a token.
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hil::web {

/// The SHA-256 digest of a token.
using TokenDigest = std::array<unsigned char, 32>;

/// One operator: a name and the digest of their token.
struct Operator {
  std::string name;
  TokenDigest token_sha256{};
};

inline constexpr std::size_t kMaxOperatorNameBytes = 32;    ///< bytes of an operator's name
inline constexpr std::size_t kMinOperatorTokenBytes = 16;   ///< bytes of a token in the operators file, at least
inline constexpr std::size_t kMaxOperatorTokenBytes = 128;  ///< bytes of a token, at most
inline constexpr std::size_t kMaxOperators = 64;            ///< operators in one file
/// The operator that hil-monitor's --token (or its random token) names.
inline constexpr char kDefaultOperatorName[] = "operator";

/// Why an operators file was refused: names the file, the key, the value (never a token's) and
/// what was expected.
class OperatorsFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The SHA-256 digest of `text`.
TokenDigest Sha256(std::string_view text);
/// `d` as 64 lowercase hex digits.
std::string DigestHex(const TokenDigest& d);
/// True when `name` is 1 to kMaxOperatorNameBytes of [A-Za-z0-9_.-].
bool ValidOperatorName(std::string_view name);
/// An operator whose token is `token` (kept as its digest).
Operator OperatorWithToken(std::string name, std::string_view token);

/// Parses the operators file's `text`; `file` names it in errors. Throws OperatorsFileError.
std::vector<Operator> ParseOperators(std::string_view text, const std::string& file);
/// Reads and parses the operators file `file`. Throws OperatorsFileError (also when it cannot be read).
std::vector<Operator> LoadOperators(const std::filesystem::path& file);

/// The operator whose token is `offered`, or nullptr. Takes the same time whichever operator
/// matches, or none.
const Operator* MatchOperator(const std::vector<Operator>& operators, std::string_view offered);

}  // namespace hil::web
