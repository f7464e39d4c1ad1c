// TLS for the monitor's servers (the panel, the Foxglove WebSocket): a server context from a PEM
// certificate (chain) and its key, and the rule that only a loopback address may be served
// without TLS (docs/operating.md, "The panel").
#pragma once

#include <openssl/ssl.h>
#include <boost/asio/ssl/context.hpp>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

namespace hil::web {

/// The PEM files of a TLS server; cert and key empty: no TLS.
struct TlsFiles {
  std::filesystem::path cert;  ///< the certificate, or a chain with the server's first
  std::filesystem::path key;   ///< its private key (unencrypted)
  /// CA certificates that sign clients' certificates: a client may then present one (it need
  /// not); one that does not verify fails the handshake. Empty: no client certificates asked.
  std::filesystem::path client_ca;
  bool enabled() const { return !cert.empty() || !key.empty(); }
};

/// Why a TLS context could not be made: the file at fault and the reason.
struct TlsError {
  enum class File : std::uint8_t { kCert, kKey, kClientCa };
  File file = File::kCert;
  std::string message;  ///< names the file and what is wrong with it
};

/// A TLS 1.2+ server context with `files`' certificate and key (checked to match), asking for
/// clients' certificates signed by `files.client_ca` if given, or the error. `ctx` is left empty
/// on error.
std::optional<TlsError> MakeServerTlsContext(const TlsFiles& files, std::unique_ptr<boost::asio::ssl::context>& ctx);

/// The common name (CN) of the certificate the peer of `ssl` presented and the context verified,
/// or "" when it presented none (or it did not verify).
std::string VerifiedPeerCommonName(SSL* ssl);

/// True when `address` is an IP literal of the loopback (127.0.0.0/8, ::1); nothing when it is
/// not an IP literal at all (Listen says so).
std::optional<bool> IsLoopback(const std::string& address);

}  // namespace hil::web
