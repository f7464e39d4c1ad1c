#include "interfaces/dds/security.hpp"

#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <openssl/x509v3.h>

#include <ctime>
#include <memory>
#include <stdexcept>

namespace hil::dds {
namespace {

[[noreturn]] void Bad(const std::filesystem::path& file, const std::string& what) {
  throw std::invalid_argument(file.string() + ": " + what);
}

std::string OpensslError() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "no detail";
  char buf[256];
  ERR_error_string_n(e, buf, sizeof buf);
  return buf;
}

struct BioFree {
  void operator()(BIO* b) const { BIO_free(b); }
};
struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
struct CrlFree {
  void operator()(X509_CRL* c) const { X509_CRL_free(c); }
};
struct StoreFree {
  void operator()(X509_STORE* s) const { X509_STORE_free(s); }
};
struct CtxFree {
  void operator()(X509_STORE_CTX* c) const { X509_STORE_CTX_free(c); }
};
struct Pkcs7Free {
  void operator()(PKCS7* p) const { PKCS7_free(p); }
};
using Bio = std::unique_ptr<BIO, BioFree>;

Bio OpenFile(const std::filesystem::path& file) {
  Bio b(BIO_new_file(file.c_str(), "r"));
  if (!b) Bad(file, "cannot be read");
  return b;
}

std::unique_ptr<X509, X509Free> ReadCertificate(const std::filesystem::path& file) {
  Bio b = OpenFile(file);
  std::unique_ptr<X509, X509Free> x(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  if (!x) Bad(file, "is not a PEM certificate (" + OpensslError() + ")");
  return x;
}

std::string CommonNameOf(X509* x) {
  char buf[256] = {};
  if (X509_NAME_get_text_by_NID(X509_get_subject_name(x), NID_commonName, buf, sizeof buf) < 0) return {};
  return buf;
}

// The signed document's content, if its signature was made by a certificate of `ca`.
std::string VerifiedContent(const std::filesystem::path& file, X509* ca, std::string_view what) {
  Bio in = OpenFile(file);
  BIO* content_raw = nullptr;
  std::unique_ptr<PKCS7, Pkcs7Free> p7(SMIME_read_PKCS7(in.get(), &content_raw));
  Bio content(content_raw);
  if (!p7) Bad(file, std::string("is not an S/MIME signed ") + std::string(what) + " (" + OpensslError() + ")");
  std::unique_ptr<X509_STORE, StoreFree> store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  // The permissions CA signs the documents itself: its certificate is the signer and the root.
  X509_STORE_set_purpose(store.get(), X509_PURPOSE_ANY);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1)
    Bad(file, std::string("its signature does not verify against the permissions CA (the ") + std::string(what) +
                  " was altered after signing, or signed by another CA): " + OpensslError());
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

// "YYYY-MM-DDTHH:MM:SS" (UTC; a trailing "Z" or fraction is ignored) as a time point.
bool ParseXmlTime(std::string_view s, std::chrono::system_clock::time_point& out) {
  std::tm tm{};
  const std::string text(s);
  if (std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour,
                  &tm.tm_min, &tm.tm_sec) != 6)
    return false;
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  out = std::chrono::system_clock::from_time_t(timegm(&tm));
  return true;
}

// True if the distinguished name `dn` ("CN=a,O=b") has the component `want` ("CN=a") exactly
// (spaces around a component ignored): CN=hil-master is not CN=hil-master-2.
bool HasComponent(std::string_view dn, std::string_view want) {
  while (!dn.empty()) {
    const std::size_t comma = dn.find(',');
    std::string_view part = dn.substr(0, comma);
    while (!part.empty() && part.front() == ' ') part.remove_prefix(1);
    while (!part.empty() && part.back() == ' ') part.remove_suffix(1);
    if (part == want) return true;
    if (comma == std::string_view::npos) break;
    dn.remove_prefix(comma + 1);
  }
  return false;
}

// The text inside the first <tag ...>...</tag> of `xml` (the rig's own documents: no nesting of
// the same tag, no CDATA), or empty.
std::string_view Element(std::string_view xml, std::string_view tag) {
  const std::string open = "<" + std::string(tag), close = "</" + std::string(tag) + ">";
  for (std::size_t a = xml.find(open); a != std::string_view::npos; a = xml.find(open, a + 1)) {
    const std::size_t after = a + open.size();
    if (after >= xml.size() || (xml[after] != '>' && xml[after] != ' ')) continue;
    const auto start = xml.find('>', after);
    const auto b = xml.find(close, start);
    if (start == std::string_view::npos || b == std::string_view::npos) return {};
    return xml.substr(start + 1, b - start - 1);
  }
  return {};
}

}  // namespace

void CheckSecurityFiles(const SecurityFiles& f, std::chrono::system_clock::time_point now) {
  ERR_clear_error();
  auto id_ca = ReadCertificate(f.identity_ca);
  auto perm_ca = ReadCertificate(f.permissions_ca);
  auto cert = ReadCertificate(f.certificate);
  const std::time_t t = std::chrono::system_clock::to_time_t(now);

  // The certificate: signed by the identity CA, valid now, not on the CRL.
  std::unique_ptr<X509_STORE, StoreFree> store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), id_ca.get());
  unsigned long flags = 0;
  {
    Bio b = OpenFile(f.crl);
    std::unique_ptr<X509_CRL, CrlFree> crl(PEM_read_bio_X509_CRL(b.get(), nullptr, nullptr, nullptr));
    if (!crl) Bad(f.crl, "is not a PEM certificate revocation list (" + OpensslError() + ")");
    X509_STORE_add_crl(store.get(), crl.get());
    flags |= X509_V_FLAG_CRL_CHECK;
  }
  std::unique_ptr<X509_STORE_CTX, CtxFree> ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
  X509_STORE_CTX_set_flags(ctx.get(), flags);
  X509_STORE_CTX_set_time(ctx.get(), 0, t);
  if (X509_verify_cert(ctx.get()) != 1)
    Bad(f.certificate, std::string("is not accepted by the identity CA ") + f.identity_ca.string() + ": " +
                           X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())));
  {
    Bio b = OpenFile(f.private_key);
    std::unique_ptr<EVP_PKEY, KeyFree> key(PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr));
    if (!key) Bad(f.private_key, "is not a PEM private key without a password (" + OpensslError() + ")");
    if (X509_check_private_key(cert.get(), key.get()) != 1)
      Bad(f.private_key, "is not the key of the certificate " + f.certificate.string());
  }

  // The two documents: untampered, and the permissions valid now.
  const std::string governance = VerifiedContent(f.governance, perm_ca.get(), "governance document");
  if (Element(governance, "domain_access_rules").empty())
    Bad(f.governance, "is not a governance document (no <domain_access_rules>)");
  const std::string permissions = VerifiedContent(f.permissions, perm_ca.get(), "permissions document");
  const std::string_view grant = Element(permissions, "grant");
  if (grant.empty()) Bad(f.permissions, "is not a permissions document (no <grant>)");
  std::chrono::system_clock::time_point not_before, not_after;
  if (!ParseXmlTime(Element(grant, "not_before"), not_before) || !ParseXmlTime(Element(grant, "not_after"), not_after))
    Bad(f.permissions, "its grant has no <validity> with <not_before> and <not_after> as YYYY-MM-DDTHH:MM:SS");
  if (now < not_before)
    Bad(f.permissions, "its grant is not valid before " + std::string(Element(grant, "not_before")) + " (UTC)");
  if (now > not_after)
    Bad(f.permissions,
        "its grant expired at " + std::string(Element(grant, "not_after")) +
            " (UTC): issue a new one (hil-rig pki init --force, or pki revoke and pki issue; docs/operating.md, "
            "\"DDS Security\")");
  const std::string cn = CommonNameOf(cert.get());
  if (!HasComponent(Element(grant, "subject_name"), "CN=" + cn))
    Bad(f.permissions, "its grant is for " + std::string(Element(grant, "subject_name")) +
                           ", not for the certificate's CN=" + cn + " (" + f.certificate.string() + ")");
}

}  // namespace hil::dds
