#include "interfaces/dds/qos.hpp"

namespace hil::dds {

Qos::Qos(TopicKind kind) : q_(dds_create_qos()) {
  switch (kind) {
    case TopicKind::kStream:
      dds_qset_reliability(q_, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(q_, DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_durability(q_, DDS_DURABILITY_VOLATILE);
      dds_qset_deadline(q_, ToDuration(kStreamDeadline));
      break;
    case TopicKind::kStreamReliable:
      // Transient local: a reader that matches late (discovery is asynchronous) still gets the
      // last kLateJoinerDepth samples, so that lockstep never waits for one that went out
      // before the match. One is not enough: the speed controller can finish steps 0 and 1
      // while hil-master still waits for the winch states of step 0 (seen in CI under load).
      dds_qset_reliability(q_, DDS_RELIABILITY_RELIABLE, ToDuration(kReliableBlocking));
      dds_qset_history(q_, DDS_HISTORY_KEEP_LAST, kLateJoinerDepth);
      dds_qset_durability(q_, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_durability_service(q_, 0, DDS_HISTORY_KEEP_LAST, kLateJoinerDepth, DDS_LENGTH_UNLIMITED,
                                  DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
      dds_qset_deadline(q_, ToDuration(kStreamDeadline));
      break;
    case TopicKind::kLockstep:
      dds_qset_reliability(q_, DDS_RELIABILITY_RELIABLE, ToDuration(kReliableBlocking));
      dds_qset_history(q_, DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_durability(q_, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_durability_service(q_, 0, DDS_HISTORY_KEEP_LAST, 1, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                                  DDS_LENGTH_UNLIMITED);
      dds_qset_liveliness(q_, DDS_LIVELINESS_AUTOMATIC, ToDuration(kLockstepLease));
      break;
    case TopicKind::kInstruction:
      // As kStreamReliable: hil-master can finish steps 0 and 1 before the speed controller's
      // reader matches, which then needs the instruction of step 0 (seen in CI across two
      // network namespaces).
      dds_qset_reliability(q_, DDS_RELIABILITY_RELIABLE, ToDuration(kReliableBlocking));
      dds_qset_history(q_, DDS_HISTORY_KEEP_LAST, kLateJoinerDepth);
      dds_qset_durability(q_, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_durability_service(q_, 0, DDS_HISTORY_KEEP_LAST, kLateJoinerDepth, DDS_LENGTH_UNLIMITED,
                                  DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
      dds_qset_deadline(q_, ToDuration(kInstructionDeadline));
      break;
    case TopicKind::kCommand:
      dds_qset_reliability(q_, DDS_RELIABILITY_RELIABLE, ToDuration(kReliableBlocking));
      dds_qset_history(q_, DDS_HISTORY_KEEP_LAST, kCommandDepth);
      dds_qset_durability(q_, DDS_DURABILITY_VOLATILE);
      break;
    case TopicKind::kStatus:
      dds_qset_reliability(q_, DDS_RELIABILITY_RELIABLE, ToDuration(kReliableBlocking));
      dds_qset_history(q_, DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_durability(q_, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_durability_service(q_, 0, DDS_HISTORY_KEEP_LAST, 1, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                                  DDS_LENGTH_UNLIMITED);
      dds_qset_liveliness(q_, DDS_LIVELINESS_AUTOMATIC, ToDuration(kLease));
      break;
    case TopicKind::kEvent:
      dds_qset_reliability(q_, DDS_RELIABILITY_RELIABLE, ToDuration(kReliableBlocking));
      dds_qset_history(q_, DDS_HISTORY_KEEP_LAST, kEventDepth);
      dds_qset_durability(q_, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_durability_service(q_, 0, DDS_HISTORY_KEEP_LAST, kEventDepth, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                                  DDS_LENGTH_UNLIMITED);
      dds_qset_liveliness(q_, DDS_LIVELINESS_AUTOMATIC, ToDuration(kLease));
      break;
  }
}

}  // namespace hil::dds
