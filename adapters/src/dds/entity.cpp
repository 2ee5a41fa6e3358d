#include "monorail/adapters/dds/entity.hpp"

namespace monorail::dds {

std::string describe(const std::string& what, dds_return_t code) {
  return what + ": " + dds_strretcode(code) + " (" + std::to_string(code) + ")";
}

DdsError::DdsError(const std::string& what, dds_return_t code)
    : std::runtime_error(describe(what, code)) {}

dds_return_t check(dds_return_t code, const std::string& what) {
  if (code < 0) throw DdsError(what, code);
  return code;
}

void Entity::reset() {
  // Deleting can only fail for a handle already gone with its parent; nothing to do then.
  if (handle_ > 0) static_cast<void>(dds_delete(handle_));
  handle_ = 0;
}

Participant::Participant(dds_domainid_t domain, const std::string& config_uri,
                         const std::optional<SecurityFiles>& security) {
  if (!config_uri.empty()) {
    domain_ = Entity(check(dds_create_domain(domain, config_uri.c_str()),
                           "creating domain " + std::to_string(domain) + " from " + config_uri));
  }
  Qos qos;
  if (security) setSecurityProperties(qos.get(), *security);
  participant_ = Entity(check(dds_create_participant(domain, qos.get(), nullptr),
                              std::string("creating a ") + (security ? "secure " : "") +
                                  "participant on domain " + std::to_string(domain)));
}

}  // namespace monorail::dds
