#pragma once
// A Cyclone DDS domain participant configured from an XML file (deploy/cyclonedds.xml: loopback only,
// no multicast), owned RAII-style. Entities created from it are deleted with it.

#include <dds/dds.h>

#include <stdexcept>
#include <string>

namespace plumbline::drivers::dds {

/// The one exception type of the DDS layer: what failed and Cyclone's reason.
class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& what, dds_return_t code)
      : std::runtime_error(what + ": " + dds_strretcode(code)), code_(code) {}
  dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

/// Throws DdsError when `rc` (an entity handle or return code) is negative.
dds_entity_t check(dds_entity_t rc, const char* what);

/// Deletes a Cyclone entity on destruction (and with it all its children).
class DdsEntity {
 public:
  DdsEntity() = default;
  explicit DdsEntity(dds_entity_t handle) : handle_(handle) {}
  ~DdsEntity() { reset(); }
  DdsEntity(DdsEntity&& other) noexcept : handle_(other.handle_) { other.handle_ = 0; }
  DdsEntity& operator=(DdsEntity&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = other.handle_;
      other.handle_ = 0;
    }
    return *this;
  }
  DdsEntity(const DdsEntity&) = delete;
  DdsEntity& operator=(const DdsEntity&) = delete;
  dds_entity_t get() const { return handle_; }
  void reset() {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = 0;
  }

 private:
  dds_entity_t handle_ = 0;
};

/// A participant on `domain_id`, the domain configured from `config_file` (empty: Cyclone's defaults
/// or CYCLONEDDS_URI).
class DdsDomain {
 public:
  DdsDomain(dds_domainid_t domain_id, const std::string& config_file);
  dds_entity_t participant() const { return participant_.get(); }
  dds_domainid_t domain_id() const { return domain_id_; }

 private:
  dds_domainid_t domain_id_;
  DdsEntity domain_;
  DdsEntity participant_;
};

}  // namespace plumbline::drivers::dds
