#include "drivers/dds/dds_endpoints.hpp"

namespace plumbline::drivers::dds {

dds_qos_t* make_qos(QosKind kind, int depth) {
  dds_qos_t* qos = dds_create_qos();
  switch (kind) {
    case QosKind::kSensor:
      dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, depth);
      break;
    case QosKind::kCommand:
      dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(10));
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_deadline(qos, kCommandDeadline);
      break;
    case QosKind::kHeartbeat:
      dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(10));
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC, kLivelinessLease);
      break;
  }
  return qos;
}

dds_entity_t create_topic(dds_entity_t participant, const dds_topic_descriptor_t* descriptor, const char* name,
                          QosKind kind) {
  dds_qos_t* qos = make_qos(kind, 1);
  const dds_entity_t topic = dds_create_topic(participant, descriptor, name, qos, nullptr);
  dds_delete_qos(qos);
  return check(topic, name);
}

}  // namespace plumbline::drivers::dds
