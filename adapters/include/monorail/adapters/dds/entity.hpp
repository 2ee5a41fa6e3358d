#pragma once
// Thin RAII over the Cyclone DDS C API: each entity is deleted with its owner, every return
// code is checked, and a failure says what was being done and what Cyclone answered.
#include <dds/dds.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "security.hpp"

namespace monorail::dds {

/// Setting up an entity failed: the service cannot run.
class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& what, dds_return_t code);
};

/// "what: Cyclone's text for code (code)".
std::string describe(const std::string& what, dds_return_t code);
/// Throws DdsError when `code` is negative; returns it otherwise.
dds_return_t check(dds_return_t code, const std::string& what);

/// Owns one entity handle and deletes it, with its children, at the end.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  Entity& operator=(Entity&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = std::exchange(other.handle_, 0);
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  ~Entity() { reset(); }

  dds_entity_t handle() const { return handle_; }

 private:
  void reset();
  dds_entity_t handle_ = 0;
};

/// One QoS object, freed at the end.
class Qos {
 public:
  Qos() : qos_(dds_create_qos()) {}
  Qos(Qos&& other) noexcept : qos_(std::exchange(other.qos_, nullptr)) {}
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  Qos& operator=(Qos&&) = delete;
  ~Qos() {
    if (qos_ != nullptr) dds_delete_qos(qos_);
  }
  dds_qos_t* get() const { return qos_; }

 private:
  dds_qos_t* qos_;
};

/// A domain participant. The domain's configuration comes from `config_uri` when it is not
/// empty (a file: URI or XML), else from CYCLONEDDS_URI; with `security`, it joins with
/// those credentials (checked before: checkCredentials()).
class Participant {
 public:
  Participant(dds_domainid_t domain, const std::string& config_uri,
              const std::optional<SecurityFiles>& security = std::nullopt);
  dds_entity_t handle() const { return participant_.handle(); }

 private:
  Entity domain_;  ///< only with an explicit configuration; deleted after the participant
  Entity participant_;
};

}  // namespace monorail::dds
