#include "monorail/adapters/dds/security.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <sys/stat.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <memory>
#include <regex>
#include <set>

namespace monorail::dds {
namespace {

template <typename T, void (*Free)(T*)>
struct Freeing {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Freeing<BIO, BIO_free_all>>;
using Certificate = std::unique_ptr<X509, Freeing<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Freeing<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Freeing<X509_STORE, X509_STORE_free>>;
using StoreContext = std::unique_ptr<X509_STORE_CTX, Freeing<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Signed = std::unique_ptr<PKCS7, Freeing<PKCS7, PKCS7_free>>;

/// A file's problem or its value: the value is empty when the problem is set.
template <typename T>
struct Checked {
  T value;
  std::optional<std::string> problem;
};

std::string fault(const std::string& file, const std::string& reason) {
  return file + ": " + reason;
}

/// OpenSSL's reason for the last failure, and its queue emptied.
std::string opensslReason() {
  const unsigned long code = ERR_peek_last_error();
  std::array<char, 256> text{};
  ERR_error_string_n(code, text.data(), text.size());
  ERR_clear_error();
  return code == 0 ? "no reason given" : text.data();
}

Checked<Bio> openFile(const std::string& file) {
  Bio bio(BIO_new_file(file.c_str(), "r"));
  if (!bio) {
    ERR_clear_error();
    return {nullptr, fault(file, std::string("cannot be read: ") + std::strerror(errno))};
  }
  return {std::move(bio), std::nullopt};
}

Checked<Certificate> readCertificate(const std::string& file) {
  auto bio = openFile(file);
  if (bio.problem) return {nullptr, bio.problem};
  Certificate certificate(PEM_read_bio_X509(bio.value.get(), nullptr, nullptr, nullptr));
  if (!certificate)
    return {nullptr, fault(file, "not a PEM certificate (" + opensslReason() + ")")};
  return {std::move(certificate), std::nullopt};
}

std::string printed(const ASN1_TIME* time) {
  Bio bio(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(bio.get(), time);
  char* data = nullptr;
  const long size = BIO_get_mem_data(bio.get(), &data);
  return std::string(data, static_cast<std::size_t>(size));
}

/// Seconds since the epoch; ASN1 times are UTC.
std::time_t epochSeconds(const ASN1_TIME* time) {
  std::tm tm{};
  ASN1_TIME_to_tm(time, &tm);
  return timegm(&tm);
}

/// The earliest expiry seen so far, and its file.
void noteExpiry(CredentialCheck& check, std::time_t expires, const std::string& file) {
  if (check.expiring.empty() || expires < check.expires) {
    check.expires = expires;
    check.expiring = file;
  }
}

std::optional<std::string> validityProblem(const std::string& file, const X509* certificate,
                                           std::time_t now) {
  const ASN1_TIME* not_before = X509_get0_notBefore(certificate);
  const ASN1_TIME* not_after = X509_get0_notAfter(certificate);
  if (X509_cmp_time(not_before, &now) > 0)
    return fault(file, "certificate not valid before " + printed(not_before));
  if (X509_cmp_time(not_after, &now) < 0)
    return fault(file, "certificate expired on " + printed(not_after));
  return std::nullopt;
}

Store storeOf(const X509* ca, std::time_t now) {
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), const_cast<X509*>(ca));
  X509_VERIFY_PARAM_set_time(X509_STORE_get0_param(store.get()), now);
  return store;
}

std::optional<std::string> issuerProblem(const std::string& file, X509* certificate,
                                         const std::string& ca_file, const X509* ca,
                                         std::time_t now) {
  Store store = storeOf(ca, now);
  StoreContext context(X509_STORE_CTX_new());
  X509_STORE_CTX_init(context.get(), store.get(), certificate, nullptr);
  if (X509_verify_cert(context.get()) == 1) return std::nullopt;
  const int error = X509_STORE_CTX_get_error(context.get());
  ERR_clear_error();
  return fault(file, std::string("not issued by the identity CA ") + ca_file + " (" +
                         X509_verify_cert_error_string(error) + ")");
}

std::optional<std::string> keyProblem(const std::string& file, X509* certificate,
                                      const std::string& certificate_file) {
  struct stat info {};
  if (::stat(file.c_str(), &info) == 0 && (info.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    return fault(file, "private key readable by others than its owner (chmod 600 it)");
  }
  auto bio = openFile(file);
  if (bio.problem) return bio.problem;
  Key key(PEM_read_bio_PrivateKey(bio.value.get(), nullptr, nullptr, nullptr));
  if (!key) return fault(file, "not an unencrypted PEM private key (" + opensslReason() + ")");
  if (X509_check_private_key(certificate, key.get()) != 1) {
    ERR_clear_error();
    return fault(file, "not the key of the certificate " + certificate_file);
  }
  return std::nullopt;
}

/// Why a signed document does not verify, from OpenSSL's reason.
std::string signatureReason(const std::string& ca_file) {
  const int reason = ERR_GET_REASON(ERR_peek_last_error());
  const std::string detail = opensslReason();
  if (reason == PKCS7_R_CERTIFICATE_VERIFY_ERROR)
    return "not signed by the permissions CA " + ca_file + " (" + detail + ")";
  if (reason == PKCS7_R_DIGEST_FAILURE || reason == PKCS7_R_SIGNATURE_FAILURE)
    return "changed after it was signed (" + detail + ")";
  return "does not verify against the permissions CA " + ca_file + " (" + detail + ")";
}

/// The signed document's content, verified as Cyclone 0.10's access control does: its
/// signer's certificate, carried in the document, issued by the permissions CA (or the CA's
/// own) and fit for signing S/MIME.
Checked<std::string> verifiedContent(const std::string& file, const std::string& ca_file,
                                     const X509* ca, std::time_t now) {
  auto bio = openFile(file);
  if (bio.problem) return {"", bio.problem};
  BIO* content = nullptr;
  Signed document(SMIME_read_PKCS7(bio.value.get(), &content));
  Bio content_owner(content);
  if (!document)
    return {"", fault(file, "not an S/MIME signed document (" + opensslReason() + ")")};
  Store store = storeOf(ca, now);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(document.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1) {
    return {"", fault(file, signatureReason(ca_file))};
  }
  char* data = nullptr;
  const long size = BIO_get_mem_data(out.get(), &data);
  return {std::string(data, static_cast<std::size_t>(size)), std::nullopt};
}

/// A distinguished name as its set of "attribute=value", the way Cyclone compares them
/// (the order does not count).
std::set<std::string> nameParts(const std::string& name) {
  std::set<std::string> parts;
  std::size_t start = 0;
  while (start <= name.size()) {
    std::size_t end = name.find_first_of(",/", start);
    if (end == std::string::npos) end = name.size();
    std::string part = name.substr(start, end - start);
    part.erase(0, part.find_first_not_of(' '));
    part.erase(part.find_last_not_of(' ') + 1);
    if (!part.empty()) parts.insert(part);
    start = end + 1;
  }
  return parts;
}

std::string subjectOf(const X509* certificate) {
  Bio bio(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(bio.get(), X509_get_subject_name(certificate), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long size = BIO_get_mem_data(bio.get(), &data);
  return std::string(data, static_cast<std::size_t>(size));
}

std::string elementText(const std::string& xml, const std::string& element) {
  const std::regex pattern("<" + element + ">\\s*([^<]*?)\\s*</" + element + ">");
  std::smatch match;
  return std::regex_search(xml, match, pattern) ? match[1].str() : std::string();
}

/// "YYYY-MM-DDTHH:MM:SS" (UTC) as seconds since the epoch, or nothing.
std::optional<std::time_t> documentTime(const std::string& text) {
  std::tm tm{};
  if (text.size() < 19 ||
      std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d", &tm.tm_year, &tm.tm_mon, &tm.tm_mday,
                  &tm.tm_hour, &tm.tm_min, &tm.tm_sec) != 6) {
    return std::nullopt;
  }
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  return timegm(&tm);
}

std::optional<std::string> grantProblem(const std::string& file, const std::string& permissions,
                                        const X509* certificate, std::time_t now,
                                        CredentialCheck& check) {
  const std::string subject = subjectOf(certificate);
  const std::regex grant_pattern("<grant[^>]*>([\\s\\S]*?)</grant>");
  for (auto it = std::sregex_iterator(permissions.begin(), permissions.end(), grant_pattern);
       it != std::sregex_iterator(); ++it) {
    const std::string grant = (*it)[1].str();
    if (nameParts(elementText(grant, "subject_name")) != nameParts(subject)) continue;
    const auto not_before = documentTime(elementText(grant, "not_before"));
    const auto not_after = documentTime(elementText(grant, "not_after"));
    if (!not_before || !not_after)
      return fault(file, "the grant of '" + subject + "' has no validity YYYY-MM-DDTHH:MM:SS");
    if (now < *not_before)
      return fault(file, "permissions not valid before " + elementText(grant, "not_before"));
    if (now > *not_after)
      return fault(file, "permissions expired on " + elementText(grant, "not_after"));
    noteExpiry(check, *not_after, file);
    return std::nullopt;
  }
  return fault(file, "no grant for the certificate's subject '" + subject + "'");
}

}  // namespace

namespace {

std::optional<std::string> problemOf(const SecurityFiles& files, std::time_t now,
                                     CredentialCheck& check) {
  auto identity_ca = readCertificate(files.identity_ca);
  if (identity_ca.problem) return identity_ca.problem;
  if (auto problem = validityProblem(files.identity_ca, identity_ca.value.get(), now))
    return problem;
  auto certificate = readCertificate(files.identity_certificate);
  if (certificate.problem) return certificate.problem;
  X509* own = certificate.value.get();
  if (auto problem = validityProblem(files.identity_certificate, own, now)) return problem;
  if (auto problem = issuerProblem(files.identity_certificate, own, files.identity_ca,
                                   identity_ca.value.get(), now)) {
    return problem;
  }
  if (auto problem = keyProblem(files.private_key, own, files.identity_certificate)) return problem;
  auto permissions_ca = readCertificate(files.permissions_ca);
  if (permissions_ca.problem) return permissions_ca.problem;
  if (auto problem = validityProblem(files.permissions_ca, permissions_ca.value.get(), now))
    return problem;
  auto governance =
      verifiedContent(files.governance, files.permissions_ca, permissions_ca.value.get(), now);
  if (governance.problem) return governance.problem;
  auto permissions =
      verifiedContent(files.permissions, files.permissions_ca, permissions_ca.value.get(), now);
  if (permissions.problem) return permissions.problem;
  noteExpiry(check, epochSeconds(X509_get0_notAfter(identity_ca.value.get())), files.identity_ca);
  noteExpiry(check, epochSeconds(X509_get0_notAfter(own)), files.identity_certificate);
  noteExpiry(check, epochSeconds(X509_get0_notAfter(permissions_ca.value.get())),
             files.permissions_ca);
  return grantProblem(files.permissions, permissions.value, own, now, check);
}

}  // namespace

CredentialCheck checkCredentials(const SecurityFiles& files, std::time_t now) {
  CredentialCheck check;
  check.problem = problemOf(files, now, check);
  return check;
}

namespace {

const char* const kPluginDir = MONORAIL_DDS_SECURITY_PLUGIN_DIR;

struct Plugin {
  const char* kind;      ///< the property's middle: dds.sec.KIND.library.*
  const char* library;   ///< file in kPluginDir
  const char* function;  ///< init_FUNCTION, finalize_FUNCTION
};
constexpr std::array<Plugin, 3> kPlugins{{
    {"auth", "libdds_security_auth.so", "authentication"},
    {"access", "libdds_security_ac.so", "access_control"},
    {"crypto", "libdds_security_crypto.so", "crypto"},
}};

std::string pluginPath(const Plugin& plugin) {
  return std::string(kPluginDir) + "/" + plugin.library;
}

}  // namespace

std::optional<std::string> pluginProblem() {
  for (const Plugin& plugin : kPlugins) {
    if (!std::filesystem::exists(pluginPath(plugin)))
      return pluginPath(plugin) + ": Cyclone's security plugin is missing (package libddsc0debian)";
  }
  return std::nullopt;
}

void setSecurityProperties(dds_qos_t* qos, const SecurityFiles& files) {
  for (const Plugin& plugin : kPlugins) {
    const std::string prefix = std::string("dds.sec.") + plugin.kind + ".library.";
    dds_qset_prop(qos, (prefix + "path").c_str(), pluginPath(plugin).c_str());
    dds_qset_prop(qos, (prefix + "init").c_str(), (std::string("init_") + plugin.function).c_str());
    dds_qset_prop(qos, (prefix + "finalize").c_str(),
                  (std::string("finalize_") + plugin.function).c_str());
  }
  const auto uri = [](const std::string& path) { return "file:" + path; };
  dds_qset_prop(qos, "dds.sec.auth.identity_ca", uri(files.identity_ca).c_str());
  dds_qset_prop(qos, "dds.sec.auth.identity_certificate", uri(files.identity_certificate).c_str());
  dds_qset_prop(qos, "dds.sec.auth.private_key", uri(files.private_key).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions_ca", uri(files.permissions_ca).c_str());
  dds_qset_prop(qos, "dds.sec.access.governance", uri(files.governance).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions", uri(files.permissions).c_str());
}

}  // namespace monorail::dds
