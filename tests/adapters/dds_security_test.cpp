// The credentials' check (adapters/dds/security.hpp) against a PKI made by
// deploy/security/make-pki, its identities valid from a day to three days from now, judged at
// moments before, inside and after that: validity is tested without waiting for it, and each
// bad credential is named with its file and the reason.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>

#include "monorail/adapters/dds/security.hpp"

namespace {

namespace fs = std::filesystem;
using monorail::dds::checkCredentials;
using monorail::dds::SecurityFiles;

constexpr std::time_t kDay = 86400;
constexpr int kDomain = 0;  ///< make-pki's production domain

/// A moment in UTC, in strftime's `format`.
std::string utc(std::time_t t, const char* format) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, format, &tm);
  return text;
}
/// As make-pki takes it: YYYYMMDDHHMMSSZ.
std::string stamp(std::time_t t) {
  return utc(t, "%Y%m%d%H%M%SZ");
}
/// As OpenSSL prints it: "Jan  1 00:00:00 2030 GMT".
std::string printed(std::time_t t) {
  return utc(t, "%b %e %H:%M:%S %Y GMT");
}

/// The identities' validity, and a moment inside it.
const std::time_t kNotBefore = std::time(nullptr) / 60 * 60 + kDay;
const std::time_t kNotAfter = kNotBefore + 2 * kDay;
const std::time_t kInside = kNotBefore + kDay;

class Credentials : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("monorail-pki-" + std::to_string(::getpid())));
    const std::string command = std::string(MONORAIL_SOURCE_DIR) + "/deploy/security/make-pki " +
                                dir_->string() + " --cranes crane-1,crane-2 --not-before " +
                                stamp(kNotBefore) + " --not-after " + stamp(kNotAfter) +
                                " > /dev/null";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static std::string file(const std::string& name) { return (*dir_ / name).string(); }
  static SecurityFiles of(const std::string& identity) {
    return {file("identity_ca.pem"),     file(identity + "/cert.pem"),
            file(identity + "/key.pem"), file("permissions_ca.pem"),
            file("governance.p7s"),      file(identity + "/permissions.p7s")};
  }
  static std::string problem(const SecurityFiles& files, std::time_t now = kInside) {
    return checkCredentials(files, now, kDomain).problem.value_or("");
  }
  static fs::path* dir_;
};
fs::path* Credentials::dir_ = nullptr;

TEST_F(Credentials, SoundOnesPassAndTellWhenTheFirstExpires) {
  const auto check = checkCredentials(of("crane-1"), kInside, kDomain);
  EXPECT_FALSE(check.problem) << *check.problem;
  EXPECT_EQ(check.expires, kNotAfter);
  EXPECT_EQ(check.expiring, file("crane-1/cert.pem"));
  EXPECT_FALSE(checkCredentials(of("dispatch"), kInside, kDomain).problem);
}

TEST_F(Credentials, ACertificateOutsideItsValidityIsRefused) {
  EXPECT_EQ(problem(of("crane-1"), kNotBefore - 60),
            file("crane-1/cert.pem") + ": certificate not valid before " + printed(kNotBefore));
  EXPECT_EQ(problem(of("crane-1"), kNotAfter),
            file("crane-1/cert.pem") + ": certificate expired on " + printed(kNotAfter));
}

TEST_F(Credentials, AnotherIdentitysKeyOrPermissionsAreRefused) {
  SecurityFiles files = of("crane-1");
  files.private_key = file("crane-2/key.pem");
  EXPECT_EQ(problem(files), file("crane-2/key.pem") + ": not the key of the certificate " +
                                file("crane-1/cert.pem"));
  files = of("crane-1");
  files.permissions = file("crane-2/permissions.p7s");
  EXPECT_EQ(problem(files), file("crane-2/permissions.p7s") +
                                ": no grant for the certificate's subject "
                                "'O=monorail-nav,OU=crane,CN=crane-1'");
}

TEST_F(Credentials, ADomainTheRulesDoNotCoverIsRefused) {
  // The governance rules domains 0 and 99; replay may join only the test domain, 99.
  EXPECT_EQ(checkCredentials(of("crane-1"), kInside, 5).problem.value_or(""),
            file("governance.p7s") + ": no domain rule for domain 5");
  EXPECT_EQ(problem(of("replay")), file("replay/permissions.p7s") +
                                       ": the grant of 'O=monorail-nav,OU=replay,CN=replay' "
                                       "allows nothing on domain 0");
  EXPECT_FALSE(checkCredentials(of("replay"), kInside, 99).problem);
}

TEST_F(Credentials, ACertificateFromAnotherCaIsRefused) {
  SecurityFiles files = of("crane-1");
  files.identity_ca = file("permissions_ca.pem");
  EXPECT_EQ(problem(files), file("crane-1/cert.pem") + ": not issued by the identity CA " +
                                file("permissions_ca.pem") +
                                " (unable to get local issuer certificate)");
}

TEST_F(Credentials, FilesThatAreNotWhatTheyShouldBeAreNamed) {
  SecurityFiles files = of("crane-1");
  files.governance = file("governance.xml");
  EXPECT_EQ(problem(files).rfind(file("governance.xml") + ": not an S/MIME signed document", 0), 0u)
      << problem(files);
  files = of("crane-1");
  files.identity_certificate = file("crane-1/key.pem");
  EXPECT_EQ(problem(files).rfind(file("crane-1/key.pem") + ": not a PEM certificate", 0), 0u)
      << problem(files);
  files = of("crane-1");
  files.permissions_ca = file("nowhere.pem");
  EXPECT_EQ(problem(files), file("nowhere.pem") + ": cannot be read: No such file or directory");
}

}  // namespace
