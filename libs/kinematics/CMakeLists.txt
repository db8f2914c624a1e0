# The kinematics of an OpenSim model in its generalised coordinates: OpenSim's functions with
# their derivatives, the bodies' frames and the markers' positions at q with analytic
# Jacobians, and inverse kinematics as OpenSim defines it (weighted marker and coordinate
# tasks). Links only the file formats (msk::io) and Eigen: no model bus, no DDS.
add_library(msk_kinematics src/function.cpp src/multibody.cpp src/forward.cpp src/inverse.cpp src/ik_tasks.cpp src/ik_record.cpp)
add_library(msk::kinematics ALIAS msk_kinematics)
target_include_directories(msk_kinematics PUBLIC include PRIVATE src)
target_link_libraries(msk_kinematics PUBLIC msk::io PRIVATE msk_warnings)
