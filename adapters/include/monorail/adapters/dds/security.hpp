#pragma once
// DDS Security (OMG DDS Security 1.1) with Cyclone's builtin plugins: a participant's
// credentials, checked before it joins so that a bad one is named with its file and reason
// (Cyclone itself only fails the participant), and handed to Cyclone as the participant's
// "dds.sec.*" properties, so that every process on a host has its own identity whatever
// domain configuration it shares. docs/security.md has the rules these files carry.
#include <dds/dds.h>

#include <ctime>
#include <optional>
#include <string>

namespace monorail::dds {

/// One identity's files, absolute paths (deploy/security/make-pki writes them).
struct SecurityFiles {
  std::string identity_ca;           ///< PEM: the CA of every participant's identity
  std::string identity_certificate;  ///< PEM: this participant's, issued by identity_ca
  std::string private_key;           ///< PEM, unencrypted, readable by its owner only
  std::string permissions_ca;        ///< PEM: the CA that signs governance and permissions
  std::string governance;            ///< S/MIME: the domain's rules
  std::string permissions;           ///< S/MIME: what this identity may publish and read
};

/// What checkCredentials() found.
struct CredentialCheck {
  std::optional<std::string> problem;  ///< "FILE: reason", the first one found
  std::time_t expires = 0;             ///< without a problem: when the first of them expires
  std::string expiring;                ///< ... and which file that is
};

/// The credentials checked for joining `domain` at `now` (the wall clock: certificates are
/// valid in it), as Cyclone 0.10's plugins will: every file reads and parses, the CAs and
/// the certificate are in their validity, the certificate is issued by the identity CA, the
/// key is the certificate's and its owner's only, both documents verify against the
/// permissions CA (signed by it, not edited since), the governance has a rule for the domain,
/// and the permissions grant the certificate's subject something on it, in their validity.
CredentialCheck checkCredentials(const SecurityFiles& files, std::time_t now, int domain);

/// The participant QoS properties that turn on Cyclone's builtin security plugins with
/// these credentials.
void setSecurityProperties(dds_qos_t* qos, const SecurityFiles& files);

/// Where the builtin plugins are (Debian's libddsc0debian), or a problem naming the folder.
std::optional<std::string> pluginProblem();

}  // namespace monorail::dds
