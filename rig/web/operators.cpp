#include "rig/web/operators.hpp"

#include <openssl/evp.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

namespace hil::web {
namespace {

constexpr std::size_t kDigestHexDigits = 64;

/// "FILE: KEY: WHAT".
[[noreturn]] void Refuse(const std::string& file, const std::string& key, const std::string& what) {
  throw OperatorsFileError(file + ": " + key + ": " + what);
}

/// A scalar's text for an error message, cut to a few bytes.
std::string Quote(const YAML::Node& n) {
  constexpr std::size_t kMaxQuoted = 40;
  if (!n.IsScalar()) return n.IsMap() ? "a mapping" : n.IsSequence() ? "a list" : "nothing";
  std::string s = n.Scalar();
  if (s.size() > kMaxQuoted) s = s.substr(0, kMaxQuoted) + "...";
  return "'" + s + "'";
}

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool ParseDigest(std::string_view hex, TokenDigest& out) {
  if (hex.size() != kDigestHexDigits) return false;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const int hi = HexValue(hex[2 * i]), lo = HexValue(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return false;
    out[i] = static_cast<unsigned char>(hi * 16 + lo);
  }
  return true;
}

}  // namespace

TokenDigest Sha256(std::string_view text) {
  TokenDigest d{};
  unsigned int n = 0;
  if (EVP_Digest(text.data(), text.size(), d.data(), &n, EVP_sha256(), nullptr) != 1 || n != d.size())
    throw std::runtime_error("OpenSSL could not compute a SHA-256 digest");
  return d;
}

std::string DigestHex(const TokenDigest& d) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s;
  for (const unsigned char b : d) {
    s += kHex[b >> 4];
    s += kHex[b & 0xf];
  }
  return s;
}

bool ValidOperatorName(std::string_view name) {
  if (name.empty() || name.size() > kMaxOperatorNameBytes) return false;
  for (const char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
          c == '-'))
      return false;
  return true;
}

Operator OperatorWithToken(std::string name, std::string_view token) { return {std::move(name), Sha256(token)}; }

std::vector<Operator> ParseOperators(std::string_view text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw OperatorsFileError(file + ": not YAML or JSON: " + e.what());
  }
  if (!root.IsMap()) Refuse(file, "(top level)", Quote(root) + ": expected a mapping with the key 'operators'");
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key != "operators") Refuse(file, key, "unknown key: expected only 'operators'");
  }
  const YAML::Node ops = root["operators"];
  if (!ops || !ops.IsMap() || ops.size() == 0)
    Refuse(file, "operators",
           Quote(ops) + ": expected a mapping of operator names to {token: ...} or {token_sha256: ...}");
  if (ops.size() > kMaxOperators)
    Refuse(file, "operators",
           std::to_string(ops.size()) + " operators: expected at most " + std::to_string(kMaxOperators));
  std::vector<Operator> out;
  for (const auto& kv : ops) {
    const std::string name = kv.first.as<std::string>();
    const std::string key = "operators." + name;
    if (!ValidOperatorName(name))
      Refuse(file, key,
             "'" + name + "' is not an operator name: expected 1 to " + std::to_string(kMaxOperatorNameBytes) +
                 " of A-Z a-z 0-9 _ . -");
    for (const Operator& o : out)
      if (o.name == name) Refuse(file, key, "named twice: expected each operator once");
    const YAML::Node& entry = kv.second;
    if (!entry.IsMap()) Refuse(file, key, Quote(entry) + ": expected {token: ...} or {token_sha256: ...}");
    Operator op{name, {}};
    int given = 0;
    for (const auto& f : entry) {
      const std::string field = f.first.as<std::string>();
      const std::string fkey = key + "." + field;
      if (!f.second.IsScalar()) Refuse(file, fkey, Quote(f.second) + ": expected a string");
      const std::string& v = f.second.Scalar();
      if (field == "token") {
        // The value is a secret: the error gives its length, never its text.
        if (v.size() < kMinOperatorTokenBytes || v.size() > kMaxOperatorTokenBytes)
          Refuse(file, fkey,
                 "a token of " + std::to_string(v.size()) + " bytes (not shown): expected " +
                     std::to_string(kMinOperatorTokenBytes) + " to " + std::to_string(kMaxOperatorTokenBytes) +
                     " bytes");
        op.token_sha256 = Sha256(v);
      } else if (field == "token_sha256") {
        if (!ParseDigest(v, op.token_sha256))
          Refuse(file, fkey, Quote(f.second) + ": expected 64 hex digits (sha256sum of the token)");
      } else {
        Refuse(file, fkey, "unknown key: expected 'token' or 'token_sha256'");
      }
      ++given;
    }
    if (given != 1) Refuse(file, key, "expected exactly one of 'token' and 'token_sha256'");
    for (const Operator& o : out)
      if (o.token_sha256 == op.token_sha256)
        Refuse(file, key, "the same token as '" + o.name + "': expected a token of its own for each operator");
    out.push_back(std::move(op));
  }
  return out;
}

std::vector<Operator> LoadOperators(const std::filesystem::path& file) {
  std::ifstream f(file, std::ios::binary);
  if (!f) throw OperatorsFileError(file.string() + ": cannot be read: expected an operators file (YAML or JSON)");
  std::ostringstream text;
  text << f.rdbuf();
  return ParseOperators(text.str(), file.string());
}

const Operator* MatchOperator(const std::vector<Operator>& operators, std::string_view offered) {
  if (offered.empty() || offered.size() > kMaxOperatorTokenBytes) return nullptr;
  const TokenDigest d = Sha256(offered);
  const Operator* match = nullptr;
  for (const Operator& o : operators) {
    unsigned char diff = 0;
    for (std::size_t i = 0; i < d.size(); ++i) diff |= static_cast<unsigned char>(d[i] ^ o.token_sha256[i]);
    // No early exit: every operator's digest is compared.
    if (diff == 0 && match == nullptr) match = &o;
  }
  return match;
}

}  // namespace hil::web
