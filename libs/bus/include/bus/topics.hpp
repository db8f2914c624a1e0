#pragma once
/// \file The product's topic names, in one place (docs/topics.md); each
/// node names the ones it uses in its own `topics` namespace. The model's parts (model/*) are
/// in model_bus/model_bus.hpp, beside their assembly.

namespace bus::topics {

// Motion capture and its fusion.
inline constexpr const char* marker_set = "motion/marker_set";    ///< MarkerSet (model QoS: transient-local)
inline constexpr const char* markers = "motion/markers";          ///< MarkerFrame per frame
inline constexpr const char* regions = "motion/regions";          ///< RegionPoses per frame
inline constexpr const char* joints = "motion/joints";            ///< JointCentres per frame
inline constexpr const char* retargeting = "fusion/retargeting";  ///< RetargetingRequest

// Muscles.
inline constexpr const char* lines = "muscle/lines";    ///< LineOfActionPaths per frame
inline constexpr const char* meshes = "muscle/mesh";    ///< DeformedMesh per muscle and frame
inline constexpr const char* fibres = "muscle/fibres";  ///< FibreSet per muscle and frame

// Scaling.
inline constexpr const char* landmarks = "scaling/landmarks";      ///< LandmarkSet, set_name "patient"
inline constexpr const char* scaling_request = "scaling/request";  ///< ScalingRequest

// Control and status.
inline constexpr const char* recorder_control = "recorder/control";  ///< RecorderCommand
inline constexpr const char* status = "status/services";             ///< ServiceStatus of every service
inline constexpr const char* launch = "status/launch";               ///< SupervisedService of every supervised process
inline constexpr const char* failover = "status/failover";           ///< FailoverClaim of every failover replica
inline constexpr const char* matches = "status/matches";             ///< ReaderMatches of every stream reader of a service

}  // namespace bus::topics
