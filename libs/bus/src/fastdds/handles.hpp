#pragma once
// Owners of the Fast DDS entities: each deletes its entity through the factory or the parent
// that created it, so an entity created before a later creation throws is deleted too.
#include "check.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <memory>
#include <string_view>

namespace bus::fastdds {

namespace dds = eprosima::fastdds::dds;

// How each kind of entity is deleted by its parent. A failed deletion (an entity whose
// children are still alive) cannot be recovered in a destructor and is left to the parent's
// own deletion.
inline void release(dds::DomainParticipant* parent, dds::Publisher* e) noexcept { parent->delete_publisher(e); }
inline void release(dds::DomainParticipant* parent, dds::Subscriber* e) noexcept { parent->delete_subscriber(e); }
inline void release(dds::DomainParticipant* parent, dds::Topic* e) noexcept { parent->delete_topic(e); }
inline void release(dds::Publisher* parent, dds::DataWriter* e) noexcept {
  e->set_listener(nullptr);
  parent->delete_datawriter(e);
}
inline void release(dds::Subscriber* parent, dds::DataReader* e) noexcept {
  // No listener call may start on an entity that is being deleted.
  e->set_listener(nullptr);
  parent->delete_datareader(e);
}

/// Deletes an entity through the parent that created it.
template <class Parent, class T>
struct ChildDeleter {
  Parent* parent = nullptr;
  void operator()(T* entity) const noexcept { release(parent, entity); }
};

/// An entity owned by this handle and deleted through its parent, which must outlive it.
template <class Parent, class T>
using Child = std::unique_ptr<T, ChildDeleter<Parent, T>>;

/// Takes ownership of `entity`, created by `parent`.
/// \throws VendorError "<action> '<subject>': entity not created" when entity is null.
template <class Parent, class T>
Child<Parent, T> own(Parent* parent, T* entity, std::string_view action, std::string_view subject = {}) {
  return Child<Parent, T>(check_created(entity, action, subject), ChildDeleter<Parent, T>{parent});
}

/// Deletes a participant with every entity it still contains.
struct ParticipantDeleter {
  void operator()(dds::DomainParticipant* participant) const noexcept {
    participant->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
  }
};

/// An owned participant.
using ParticipantHandle = std::unique_ptr<dds::DomainParticipant, ParticipantDeleter>;

}  // namespace bus::fastdds
