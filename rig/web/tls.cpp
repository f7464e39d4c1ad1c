#include "rig/web/tls.hpp"

#include <boost/asio/ip/address.hpp>

#include <openssl/err.h>
#include <openssl/ssl.h>
#include <openssl/x509.h>

namespace hil::web {

std::optional<TlsError> MakeServerTlsContext(const TlsFiles& files, std::unique_ptr<boost::asio::ssl::context>& ctx) {
  namespace ssl = boost::asio::ssl;
  ctx.reset();
  if (files.cert.empty()) return TlsError{false, "no certificate for the key '" + files.key.string() + "'"};
  if (files.key.empty()) return TlsError{true, "no key for the certificate '" + files.cert.string() + "'"};
  auto c = std::make_unique<ssl::context>(ssl::context::tls_server);
  c->set_options(ssl::context::default_workarounds | ssl::context::no_sslv2 | ssl::context::no_sslv3 |
                 ssl::context::no_tlsv1 | ssl::context::no_tlsv1_1 | ssl::context::single_dh_use);
  boost::system::error_code ec;
  c->use_certificate_chain_file(files.cert.string(), ec);
  if (ec)
    return TlsError{false, "'" + files.cert.string() + "' is not a PEM certificate that can be used: " + ec.message()};
  c->use_private_key_file(files.key.string(), ssl::context::pem, ec);
  if (ec && ERR_GET_REASON(static_cast<unsigned long>(ec.value())) == X509_R_KEY_VALUES_MISMATCH)
    return TlsError{true,
                    "'" + files.key.string() + "' is not the key of the certificate '" + files.cert.string() + "'"};
  if (ec) return TlsError{true, "'" + files.key.string() + "' is not an unencrypted PEM private key: " + ec.message()};
  if (SSL_CTX_check_private_key(c->native_handle()) != 1)
    return TlsError{true,
                    "'" + files.key.string() + "' is not the key of the certificate '" + files.cert.string() + "'"};
  ctx = std::move(c);
  return std::nullopt;
}

std::optional<bool> IsLoopback(const std::string& address) {
  boost::system::error_code ec;
  const boost::asio::ip::address a = boost::asio::ip::make_address(address, ec);
  if (ec) return std::nullopt;
  return a.is_loopback();
}

}  // namespace hil::web
