// TLS for the monitor's servers (the panel, the Foxglove WebSocket): a server context from a PEM
// certificate (chain) and its key, and the rule that only a loopback address may be served
// without TLS (docs/operating.md, "The panel").
#pragma once

#include <boost/asio/ssl/context.hpp>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

namespace hil::web {

/// The PEM files of a TLS server; both empty: no TLS.
struct TlsFiles {
  std::filesystem::path cert;  ///< the certificate, or a chain with the server's first
  std::filesystem::path key;   ///< its private key (unencrypted)
  bool enabled() const { return !cert.empty() || !key.empty(); }
};

/// Why a TLS context could not be made: the file at fault and the reason.
struct TlsError {
  bool key = false;     ///< true: the key file; false: the certificate
  std::string message;  ///< names the file and what is wrong with it
};

/// A TLS 1.2+ server context with `files`' certificate and key (checked to match), or the error.
/// `ctx` is left empty on error.
std::optional<TlsError> MakeServerTlsContext(const TlsFiles& files, std::unique_ptr<boost::asio::ssl::context>& ctx);

/// True when `address` is an IP literal of the loopback (127.0.0.0/8, ::1); nothing when it is
/// not an IP literal at all (Listen says so).
std::optional<bool> IsLoopback(const std::string& address);

}  // namespace hil::web
