#pragma once
// What the generated wire_fastdds.cpp provides per topic type: the fastddsgen
// TopicDataType and conversions between msk::wire structs and fastddsgen classes.
#include <fastdds/dds/topic/TopicDataType.hpp>

namespace bus::detail {

struct FastddsTypeOps {
  eprosima::fastdds::dds::TopicDataType* (*make_type)();  ///< new generated PubSubType
  void* (*create_sample)();                               ///< new generated sample
  void (*destroy_sample)(void* sample);
  /// Copies the application sample into a generated sample (one copy of bulk arrays).
  void (*to_fd)(const void* app, void* fd_sample);
  /// Moves the generated sample's bulk arrays into the application sample.
  void (*from_fd)(void* fd_sample, void* app);
};

}  // namespace bus::detail
