#include "rig/web/tls.hpp"

#include <boost/asio/ip/address.hpp>

#include <openssl/err.h>
#include <openssl/ssl.h>
#include <openssl/x509.h>

namespace hil::web {

std::optional<TlsError> MakeServerTlsContext(const TlsFiles& files, std::unique_ptr<boost::asio::ssl::context>& ctx) {
  namespace ssl = boost::asio::ssl;
  ctx.reset();
  if (files.cert.empty())
    return TlsError{TlsError::File::kCert, "no certificate for the key '" + files.key.string() + "'"};
  if (files.key.empty())
    return TlsError{TlsError::File::kKey, "no key for the certificate '" + files.cert.string() + "'"};
  auto c = std::make_unique<ssl::context>(ssl::context::tls_server);
  c->set_options(ssl::context::default_workarounds | ssl::context::no_sslv2 | ssl::context::no_sslv3 |
                 ssl::context::no_tlsv1 | ssl::context::no_tlsv1_1 | ssl::context::single_dh_use);
  boost::system::error_code ec;
  c->use_certificate_chain_file(files.cert.string(), ec);
  if (ec)
    return TlsError{TlsError::File::kCert,
                    "'" + files.cert.string() + "' is not a PEM certificate that can be used: " + ec.message()};
  c->use_private_key_file(files.key.string(), ssl::context::pem, ec);
  if (ec && ERR_GET_REASON(static_cast<unsigned long>(ec.value())) == X509_R_KEY_VALUES_MISMATCH)
    return TlsError{TlsError::File::kKey,
                    "'" + files.key.string() + "' is not the key of the certificate '" + files.cert.string() + "'"};
  if (ec)
    return TlsError{TlsError::File::kKey,
                    "'" + files.key.string() + "' is not an unencrypted PEM private key: " + ec.message()};
  if (SSL_CTX_check_private_key(c->native_handle()) != 1)
    return TlsError{TlsError::File::kKey,
                    "'" + files.key.string() + "' is not the key of the certificate '" + files.cert.string() + "'"};
  if (!files.client_ca.empty()) {
    c->load_verify_file(files.client_ca.string(), ec);
    if (ec)
      return TlsError{TlsError::File::kClientCa,
                      "'" + files.client_ca.string() + "' is not a file of PEM CA certificates: " + ec.message()};
    // Asked, not required: a viewer's browser has none.
    c->set_verify_mode(ssl::verify_peer, ec);
    // With clients verified, OpenSSL resumes a TLS session only within a named context; without
    // one a browser's resumed connection (its next request, its WebSocket) fails the handshake.
    static constexpr unsigned char kSessionContext[] = "hil-panel";
    SSL_CTX_set_session_id_context(c->native_handle(), kSessionContext, sizeof kSessionContext - 1);
  }
  ctx = std::move(c);
  return std::nullopt;
}

std::string VerifiedPeerCommonName(SSL* ssl) {
  X509* cert = SSL_get1_peer_certificate(ssl);
  if (cert == nullptr) return {};
  std::string cn;
  if (SSL_get_verify_result(ssl) == X509_V_OK) {
    constexpr int kMaxCommonName = 64;  // RFC 5280's ub-common-name
    char buf[kMaxCommonName + 1] = {};
    const int n = X509_NAME_get_text_by_NID(X509_get_subject_name(cert), NID_commonName, buf, sizeof buf);
    if (n > 0 && n <= kMaxCommonName) cn.assign(buf, static_cast<std::size_t>(n));
  }
  X509_free(cert);
  return cn;
}

std::optional<bool> IsLoopback(const std::string& address) {
  boost::system::error_code ec;
  const boost::asio::ip::address a = boost::asio::ip::make_address(address, ec);
  if (ec) return std::nullopt;
  return a.is_loopback();
}

}  // namespace hil::web
