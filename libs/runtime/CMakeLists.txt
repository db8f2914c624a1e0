# The node runtime behind every service's main: stop signals, the run loop with --seconds /
# --frames and the progress line, and the service's status on status/services with a real
# state (starting, ready, degraded, stopping); the frames an input stream skipped; failover
# replicas (claims on status/failover, the resend of what a dead primary may not have sent).
find_package(CLI11 REQUIRED)
add_library(msk_runtime src/status.cpp src/run_loop.cpp src/notify.cpp src/frame_gaps.cpp src/failover.cpp
  src/worker_priority.cpp src/memory_policy.cpp src/reader_matches.cpp)
add_library(msk::runtime ALIAS msk_runtime)
target_include_directories(msk_runtime PUBLIC include)
target_link_libraries(msk_runtime PUBLIC msk::bus msk::timing CLI11::CLI11 PRIVATE msk_warnings)
