#include "platform/dds/entities.h"

#include <cstdio>
#include <cstdlib>

namespace swarmproof::dds {

Error DdsError(std::string_view call, dds_return_t rc) { return Error{std::string(call) + ": " + dds_strretcode(rc)}; }

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    Reset();
    handle_ = std::exchange(other.handle_, 0);
  }
  return *this;
}

void Entity::Reset() {
  // A parent's deletion may have taken this entity already; Cyclone then
  // answers BAD_PARAMETER or ALREADY_DELETED, which is fine.
  if (handle_ > 0) dds_delete(handle_);
  handle_ = 0;
}

// ---- Domain

Result<Domain> Domain::Create(uint32_t domain_id, const NetworkConfig& config) {
  if (domain_id > kMaxDomainId) {
    return Error{"DDS domain id " + std::to_string(domain_id) + " is above " + std::to_string(kMaxDomainId)};
  }
  Result<std::string> xml = CycloneConfigXml(config);
  if (!xml.ok()) return Error{"DDS network configuration: " + xml.error()};

  dds_entity_t domain = dds_create_domain(domain_id, xml->c_str());
  if (domain < 0) {
    std::string reason = DdsError("dds_create_domain(" + std::to_string(domain_id) + ")", domain).message;
    if (domain == DDS_RETCODE_PRECONDITION_NOT_MET) {
      reason += " (this process already has that domain: use Domain::AddParticipant)";
    } else {
      reason += " (is interface '" + config.interface + "' up? Cyclone logs the details to stderr)";
    }
    return Error{reason};
  }
  Entity owned_domain(domain);
  // The domain exists, so this participant joins it rather than creating a
  // default-configured one.
  dds_entity_t participant = dds_create_participant(domain_id, nullptr, nullptr);
  if (participant < 0) return DdsError("dds_create_participant(" + std::to_string(domain_id) + ")", participant);
  return Domain(std::move(owned_domain), Participant(Entity(participant), domain_id), domain_id,
                std::move(xml).value());
}

Domain Domain::CreateOrDie(uint32_t domain_id, const NetworkConfig& config) {
  Result<Domain> domain = Create(domain_id, config);
  if (!domain.ok()) {
    std::fprintf(stderr, "swarmproof: cannot create DDS domain %u: %s\n", domain_id, domain.error().c_str());
    std::abort();
  }
  return std::move(domain).value();
}

Result<Participant> Domain::AddParticipant() const {
  dds_entity_t participant = dds_create_participant(id_, nullptr, nullptr);
  if (participant < 0) return DdsError("dds_create_participant(" + std::to_string(id_) + ")", participant);
  return Participant(Entity(participant), id_);
}

// ---- Qos

Qos Qos::Of(const QosSpec& spec) {
  switch (spec.preset) {
    case QosSpec::Preset::kBestEffortLatest: return BestEffortLatest();
    case QosSpec::Preset::kReliable: return Reliable(spec.depth);
    case QosSpec::Preset::kReliableTransientLocal: return ReliableTransientLocal();
  }
  return BestEffortLatest();  // not reached: every preset is handled above
}

Qos Qos::BestEffortLatest() {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  return Qos(qos);
}

Qos Qos::Reliable(int32_t depth) {
  dds_qos_t* qos = dds_create_qos();
  // A writer whose readers lag blocks at most this long, then fails the
  // write: the daemon's loop must not stall behind one slow peer.
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, depth);
  return Qos(qos);
}

Qos Qos::ReliableTransientLocal() {
  dds_qos_t* qos = dds_create_qos();
  // Announcements are rare and may be tens of megabytes: allow more time.
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  return Qos(qos);
}

Qos::Qos(const Qos& other) : qos_(dds_create_qos()) { dds_copy_qos(qos_.get(), other.qos_.get()); }

Qos& Qos::operator=(const Qos& other) {
  if (this != &other) {
    qos_.reset(dds_create_qos());
    dds_copy_qos(qos_.get(), other.qos_.get());
  }
  return *this;
}

// ---- Endpoint

Result<Endpoint> Endpoint::Create(Kind kind, dds_entity_t participant, dds_entity_t topic, std::string topic_name,
                                  std::vector<std::string> partitions, Qos qos) {
  Endpoint endpoint(kind, participant, topic, std::move(topic_name), std::move(qos));
  Result<Made> made = endpoint.Make(partitions);
  if (!made.ok()) return Error{made.error()};
  endpoint.group_ = std::move(made->group);
  endpoint.endpoint_ = made->endpoint;
  endpoint.partitions_ = std::move(partitions);
  return endpoint;
}

Result<Endpoint::Made> Endpoint::Make(const std::vector<std::string>& partitions) const {
  const bool writer = kind_ == Kind::kWriter;
  std::vector<const char*> names;
  names.reserve(partitions.size());
  for (const std::string& name : partitions) names.push_back(name.c_str());
  dds_qos_t* group_qos = dds_create_qos();
  dds_qset_partition(group_qos, static_cast<uint32_t>(names.size()), names.empty() ? nullptr : names.data());
  dds_entity_t group = writer ? dds_create_publisher(participant_, group_qos, nullptr)
                              : dds_create_subscriber(participant_, group_qos, nullptr);
  dds_delete_qos(group_qos);
  if (group < 0) return DdsError(writer ? "dds_create_publisher" : "dds_create_subscriber", group);
  Entity owned_group(group);
  dds_entity_t endpoint = writer ? dds_create_writer(group, topic_, qos_.get(), nullptr)
                                 : dds_create_reader(group, topic_, qos_.get(), nullptr);
  if (endpoint < 0) {
    return DdsError(std::string(writer ? "dds_create_writer(" : "dds_create_reader(") + topic_name_ + ")", endpoint);
  }
  return Made{std::move(owned_group), endpoint};
}

Result<uint32_t> Endpoint::MatchedCount() const {
  if (kind_ == Kind::kWriter) {
    dds_publication_matched_status_t status;
    dds_return_t rc = dds_get_publication_matched_status(endpoint_, &status);
    if (rc < 0) return DdsError("dds_get_publication_matched_status", rc);
    return status.current_count;
  }
  dds_subscription_matched_status_t status;
  dds_return_t rc = dds_get_subscription_matched_status(endpoint_, &status);
  if (rc < 0) return DdsError("dds_get_subscription_matched_status", rc);
  return status.current_count;
}

Status Endpoint::Repartition(std::vector<std::string> partitions) {
  Result<Made> made = Make(partitions);
  if (!made.ok()) return Error{made.error()};
  if (waitset_ != 0) {
    dds_entity_t condition = dds_create_readcondition(made->endpoint, DDS_ANY_STATE);
    if (condition < 0) return DdsError("dds_create_readcondition", condition);
    dds_return_t rc = dds_waitset_attach(waitset_, condition, attach_arg_);
    if (rc == DDS_RETCODE_BAD_PARAMETER || rc == DDS_RETCODE_ALREADY_DELETED) {
      waitset_ = 0;  // the WaitSet is gone; the unused condition goes with the reader
    } else if (rc < 0) {
      return DdsError("dds_waitset_attach", rc);
    }
  }
  // Deletes the old group with its writer/reader and read condition, which
  // also detaches that condition from the wait set.
  group_ = std::move(made->group);
  endpoint_ = made->endpoint;
  partitions_ = std::move(partitions);
  return OkStatus();
}

Status Endpoint::AttachTo(dds_entity_t waitset, dds_attach_t arg) {
  if (kind_ != Kind::kReader) return Error{"only a reader can be attached to a wait set"};
  if (waitset_ != 0) return Error{"this reader is attached to a wait set already"};
  dds_entity_t condition = dds_create_readcondition(endpoint_, DDS_ANY_STATE);
  if (condition < 0) return DdsError("dds_create_readcondition", condition);
  dds_return_t rc = dds_waitset_attach(waitset, condition, arg);
  if (rc < 0) {
    dds_delete(condition);
    return DdsError("dds_waitset_attach", rc);
  }
  waitset_ = waitset;
  attach_arg_ = arg;
  return OkStatus();
}

// ---- WaitSet

Result<WaitSet> WaitSet::Create(const Participant& participant) {
  dds_entity_t waitset = dds_create_waitset(participant.handle());
  if (waitset < 0) return DdsError("dds_create_waitset", waitset);
  Entity owned_waitset(waitset);
  dds_entity_t wake = dds_create_guardcondition(participant.handle());
  if (wake < 0) return DdsError("dds_create_guardcondition", wake);
  Entity owned_wake(wake);
  dds_return_t rc = dds_waitset_attach(waitset, wake, kWakeArg);
  if (rc < 0) return DdsError("dds_waitset_attach", rc);
  return WaitSet(std::move(owned_waitset), std::move(owned_wake));
}

Status WaitSet::AttachReader(Endpoint& reader) {
  Status attached = reader.AttachTo(waitset_.get(), static_cast<dds_attach_t>(attached_ + 1));
  if (attached.ok()) ++attached_;
  return attached;
}

Result<size_t> WaitSet::Wait(std::chrono::milliseconds timeout) {
  std::vector<dds_attach_t> triggered(attached_ + 1);
  const dds_duration_t relative = timeout.count() > 0 ? DDS_MSECS(timeout.count()) : 0;
  dds_return_t n = dds_waitset_wait(waitset_.get(), triggered.data(), triggered.size(), relative);
  if (n < 0) return DdsError("dds_waitset_wait", n);
  size_t readers = 0;
  for (size_t i = 0; i < static_cast<size_t>(n) && i < triggered.size(); ++i) {
    if (triggered[i] == kWakeArg) {
      bool was_set = false;
      dds_take_guardcondition(wake_.get(), &was_set);  // reset for the next Wait
    } else {
      ++readers;
    }
  }
  return readers;
}

Status WaitSet::Wake() {
  dds_return_t rc = dds_set_guardcondition(wake_.get(), true);
  if (rc < 0) return DdsError("dds_set_guardcondition", rc);
  return OkStatus();
}

}  // namespace swarmproof::dds
