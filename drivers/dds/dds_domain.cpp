#include "drivers/dds/dds_domain.hpp"

#include <fstream>
#include <sstream>

namespace plumbline::drivers::dds {

dds_entity_t check(dds_entity_t rc, const char* what) {
  if (rc < 0) throw DdsError(what, rc);
  return rc;
}

DdsDomain::DdsDomain(dds_domainid_t domain_id, const std::string& config_file) : domain_id_(domain_id) {
  if (!config_file.empty()) {
    std::ifstream in(config_file);
    if (!in) throw DdsError("cannot read the DDS configuration " + config_file, DDS_RETCODE_BAD_PARAMETER);
    std::stringstream xml;
    xml << in.rdbuf();
    // A domain can be created once per process: when it exists already (another link in the same
    // process, as in tests), its configuration stands and the participant joins it.
    const dds_entity_t domain = dds_create_domain(domain_id, xml.str().c_str());
    if (domain > 0) {
      domain_ = DdsEntity(domain);
    } else if (domain != DDS_RETCODE_PRECONDITION_NOT_MET) {
      check(domain, ("creating DDS domain from " + config_file).c_str());
    }
  }
  participant_ = DdsEntity(check(dds_create_participant(domain_id, nullptr, nullptr), "creating a DDS participant"));
}

}  // namespace plumbline::drivers::dds
