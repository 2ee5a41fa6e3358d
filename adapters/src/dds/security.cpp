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
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <regex>
#include <set>
#include <vector>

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

/// OpenSSL's reason for the last failure with its detail ("Verify error: ..."), and its queue
/// emptied.
std::string opensslReason() {
  const char* data = nullptr;
  int flags = 0;
  const unsigned long code = ERR_peek_last_error_data(&data, &flags);
  std::array<char, 256> text{};
  ERR_error_string_n(code, text.data(), text.size());
  std::string reason = code == 0 ? "no reason given" : text.data();
  if (data != nullptr && (flags & ERR_TXT_STRING) != 0 && *data != '\0')
    reason += ": " + std::string(data);
  ERR_clear_error();
  return reason;
}

/// What a memory BIO holds.
std::string textOf(BIO* bio) {
  char* data = nullptr;
  const long size = BIO_get_mem_data(bio, &data);
  return size > 0 ? std::string(data, static_cast<std::size_t>(size)) : std::string();
}

Bio memoryBio() {
  Bio bio(BIO_new(BIO_s_mem()));
  if (!bio) throw std::bad_alloc();
  return bio;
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
  Bio bio = memoryBio();
  ASN1_TIME_print(bio.get(), time);
  return textOf(bio.get());
}

/// Seconds since the epoch of an ASN1 time (UTC), or nothing when it does not read.
std::optional<std::time_t> epochSeconds(const ASN1_TIME* time) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(time, &tm) != 1) return std::nullopt;
  return timegm(&tm);
}

/// The earliest expiry seen so far, and its file.
void noteExpiry(CredentialCheck& check, std::time_t expires, const std::string& file) {
  if (check.expiring.empty() || expires < check.expires) {
    check.expires = expires;
    check.expiring = file;
  }
}

/// A certificate outside its validity; on success its end noted.
std::optional<std::string> validityProblem(const std::string& file, const X509* certificate,
                                           std::time_t now, CredentialCheck& check) {
  const ASN1_TIME* not_before = X509_get0_notBefore(certificate);
  const ASN1_TIME* not_after = X509_get0_notAfter(certificate);
  const auto from = epochSeconds(not_before);
  const auto until = epochSeconds(not_after);
  if (!from || !until) return fault(file, "certificate validity does not read");
  if (now < *from) return fault(file, "certificate not valid before " + printed(not_before));
  if (now >= *until) return fault(file, "certificate expired on " + printed(not_after));
  noteExpiry(check, *until, file);
  return std::nullopt;
}

Store storeOf(const X509* ca, std::time_t now) {
  Store store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), const_cast<X509*>(ca)) != 1)
    throw std::bad_alloc();
  X509_VERIFY_PARAM_set_time(X509_STORE_get0_param(store.get()), now);
  return store;
}

std::optional<std::string> issuerProblem(const std::string& file, X509* certificate,
                                         const std::string& ca_file, const X509* ca,
                                         std::time_t now) {
  Store store = storeOf(ca, now);
  StoreContext context(X509_STORE_CTX_new());
  if (!context || X509_STORE_CTX_init(context.get(), store.get(), certificate, nullptr) != 1)
    throw std::bad_alloc();
  if (X509_verify_cert(context.get()) == 1) return std::nullopt;
  const int error = X509_STORE_CTX_get_error(context.get());
  ERR_clear_error();
  const std::string detail = X509_verify_cert_error_string(error);
  if (error == X509_V_ERR_CERT_SIGNATURE_FAILURE)
    return fault(file, "its signature does not verify against the identity CA " + ca_file +
                           ": changed after it was issued (" + detail + ")");
  return fault(file, "not issued by the identity CA " + ca_file + " (" + detail + ")");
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
  const unsigned long code = ERR_peek_last_error();
  const int reason = ERR_GET_LIB(code) == ERR_LIB_PKCS7 ? ERR_GET_REASON(code) : 0;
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
  Bio out = memoryBio();
  if (PKCS7_verify(document.get(), nullptr, store.get(), content, out.get(), PKCS7_TEXT) != 1) {
    return {"", fault(file, signatureReason(ca_file))};
  }
  return {textOf(out.get()), std::nullopt};
}

/// The attributes of a distinguished name, "attribute=value" each, as Cyclone splits them.
std::set<std::string> nameParts(const std::string& name) {
  std::set<std::string> parts;
  std::size_t start = 0;
  while (start <= name.size()) {
    std::size_t end = name.find_first_of(",/|", start);
    if (end == std::string::npos) end = name.size();
    std::string part = name.substr(start, end - start);
    part.erase(0, part.find_first_not_of(' '));
    part.erase(part.find_last_not_of(' ') + 1);
    if (!part.empty()) parts.insert(part);
    start = end + 1;
  }
  return parts;
}

/// Cyclone's match of a grant to an identity: every attribute of the certificate's subject is
/// in the grant's, with the same value.
bool grantsSubject(const std::string& grant_subject, const std::string& certificate_subject) {
  const std::set<std::string> granted = nameParts(grant_subject);
  for (const std::string& part : nameParts(certificate_subject)) {
    if (granted.count(part) == 0) return false;
  }
  return true;
}

std::string subjectOf(const X509* certificate) {
  Bio bio = memoryBio();
  X509_NAME_print_ex(bio.get(), X509_get_subject_name(certificate), 0, XN_FLAG_RFC2253);
  return textOf(bio.get());
}

std::string elementText(const std::string& xml, const std::string& element) {
  const std::regex pattern("<" + element + ">\\s*([^<]*?)\\s*</" + element + ">");
  std::smatch match;
  return std::regex_search(xml, match, pattern) ? match[1].str() : std::string();
}

/// Every `<element>...</element>` of the text, in order (no nesting of the same element).
std::vector<std::string> elements(const std::string& xml, const std::string& element) {
  std::vector<std::string> found;
  const std::string open = "<" + element;
  const std::string close = "</" + element + ">";
  for (std::size_t at = xml.find(open); at != std::string::npos; at = xml.find(open, at)) {
    const std::size_t body = xml.find('>', at);
    const std::size_t end = xml.find(close, at);
    if (body == std::string::npos || end == std::string::npos) break;
    found.push_back(xml.substr(body + 1, end - body - 1));
    at = end + close.size();
  }
  return found;
}

/// The document without its comments: a grant commented out grants nothing.
std::string withoutComments(std::string xml) {
  for (std::size_t at = xml.find("<!--"); at != std::string::npos; at = xml.find("<!--", at)) {
    const std::size_t end = xml.find("-->", at);
    xml.erase(at, end == std::string::npos ? std::string::npos : end + 3 - at);
  }
  return xml;
}

/// "YYYY-MM-DDTHH:MM:SS" with an optional "Z" or "+hh:mm" / "-hh:mm" (UTC without one), as
/// seconds since the epoch, or nothing.
std::optional<std::time_t> documentTime(const std::string& text) {
  std::tm tm{};
  if (text.size() < 19 ||
      std::sscanf(text.c_str(), "%4d-%2d-%2dT%2d:%2d:%2d", &tm.tm_year, &tm.tm_mon, &tm.tm_mday,
                  &tm.tm_hour, &tm.tm_min, &tm.tm_sec) != 6) {
    return std::nullopt;
  }
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  std::time_t seconds = timegm(&tm);
  const std::string zone = text.substr(19);
  int hours = 0, minutes = 0;
  if ((zone.size() == 6 && (zone[0] == '+' || zone[0] == '-')) &&
      std::sscanf(zone.c_str() + 1, "%2d:%2d", &hours, &minutes) == 2) {
    const std::time_t offset = hours * 3600 + minutes * 60;
    seconds += zone[0] == '+' ? -offset : offset;
  } else if (!zone.empty() && zone != "Z") {
    return std::nullopt;
  }
  return seconds;
}

/// Whether a `<domains>` element names the domain (`<id>` or `<id_range>`).
bool coversDomain(const std::string& domains, int domain) {
  for (const std::string& id : elements(domains, "id")) {
    if (std::atoi(id.c_str()) == domain) return true;
  }
  for (const std::string& range : elements(domains, "id_range")) {
    const std::string min = elementText(range, "min");
    const std::string max = elementText(range, "max");
    if ((min.empty() || domain >= std::atoi(min.c_str())) &&
        (max.empty() || domain <= std::atoi(max.c_str()))) {
      return true;
    }
  }
  return false;
}

std::optional<std::string> governanceProblem(const std::string& file, const std::string& xml,
                                             int domain) {
  for (const std::string& rule : elements(withoutComments(xml), "domain_rule")) {
    for (const std::string& domains : elements(rule, "domains")) {
      if (coversDomain(domains, domain)) return std::nullopt;
    }
  }
  return fault(file, "no domain rule for domain " + std::to_string(domain));
}

/// The grant of the certificate's subject: in its validity, allowing something on the domain;
/// on success its end noted.
std::optional<std::string> grantProblem(const std::string& file, const std::string& permissions,
                                        const X509* certificate, std::time_t now, int domain,
                                        CredentialCheck& check) {
  const std::string subject = subjectOf(certificate);
  for (const std::string& grant : elements(withoutComments(permissions), "grant")) {
    if (!grantsSubject(elementText(grant, "subject_name"), subject)) continue;
    const auto not_before = documentTime(elementText(grant, "not_before"));
    const auto not_after = documentTime(elementText(grant, "not_after"));
    if (!not_before || !not_after)
      return fault(file, "the grant of '" + subject + "' has no validity YYYY-MM-DDTHH:MM:SS");
    if (now <= *not_before)
      return fault(file, "permissions not valid before " + elementText(grant, "not_before"));
    if (now >= *not_after)
      return fault(file, "permissions expired on " + elementText(grant, "not_after"));
    bool allowed = false;
    for (const std::string& rule : elements(grant, "allow_rule")) {
      for (const std::string& domains : elements(rule, "domains")) {
        allowed = allowed || coversDomain(domains, domain);
      }
    }
    if (!allowed)
      return fault(file, "the grant of '" + subject + "' allows nothing on domain " +
                             std::to_string(domain));
    noteExpiry(check, *not_after, file);
    return std::nullopt;
  }
  return fault(file, "no grant for the certificate's subject '" + subject + "'");
}

std::optional<std::string> problemOf(const SecurityFiles& files, std::time_t now, int domain,
                                     CredentialCheck& check) {
  auto identity_ca = readCertificate(files.identity_ca);
  if (identity_ca.problem) return identity_ca.problem;
  if (auto problem = validityProblem(files.identity_ca, identity_ca.value.get(), now, check))
    return problem;
  auto certificate = readCertificate(files.identity_certificate);
  if (certificate.problem) return certificate.problem;
  X509* identity = certificate.value.get();
  if (auto problem = validityProblem(files.identity_certificate, identity, now, check))
    return problem;
  if (auto problem = issuerProblem(files.identity_certificate, identity, files.identity_ca,
                                   identity_ca.value.get(), now)) {
    return problem;
  }
  if (auto problem = keyProblem(files.private_key, identity, files.identity_certificate))
    return problem;
  auto permissions_ca = readCertificate(files.permissions_ca);
  if (permissions_ca.problem) return permissions_ca.problem;
  if (auto problem = validityProblem(files.permissions_ca, permissions_ca.value.get(), now, check))
    return problem;
  auto governance =
      verifiedContent(files.governance, files.permissions_ca, permissions_ca.value.get(), now);
  if (governance.problem) return governance.problem;
  if (auto problem = governanceProblem(files.governance, governance.value, domain)) return problem;
  auto permissions =
      verifiedContent(files.permissions, files.permissions_ca, permissions_ca.value.get(), now);
  if (permissions.problem) return permissions.problem;
  return grantProblem(files.permissions, permissions.value, identity, now, domain, check);
}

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

CredentialCheck checkCredentials(const SecurityFiles& files, std::time_t now, int domain) {
  CredentialCheck check;
  check.problem = problemOf(files, now, domain, check);
  return check;
}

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
