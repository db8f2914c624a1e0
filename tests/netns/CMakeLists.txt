# "Services on different hosts", smallest form: two network namespaces joined by a veth pair,
# unicast discovery between them, all four writer/reader vendor pairs (see two_hosts.sh).
# Needs root (ip netns); otherwise the script exits 77 and ctest reports the test as skipped.
# Runs serially: it creates namespaces and takes several seconds of wall time per pair.
add_test(NAME two_hosts_netns
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/two_hosts.sh $<TARGET_FILE:msk-bus-demo> ${PROJECT_SOURCE_DIR}/deploy/netns)
set_tests_properties(two_hosts_netns PROPERTIES
  SKIP_RETURN_CODE 77
  TIMEOUT 180
  RUN_SERIAL TRUE
  LABELS "netns;interop")
# msk-launch across two namespace hosts (a launcher inside each), the phantom pipeline split
# over them; domain 163.
add_test(NAME launch_hosts_netns
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/launch_hosts.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 163)
set_tests_properties(launch_hosts_netns PROPERTIES
  SKIP_RETURN_CODE 77
  TIMEOUT 300
  RUN_SERIAL TRUE
  LABELS "netns")
# The same with DDS Security on every participant of both hosts, the link captured; domain 183.
add_test(NAME launch_hosts_secure_netns
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/launch_hosts.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 183 secure)
set_tests_properties(launch_hosts_secure_netns PROPERTIES
  SKIP_RETURN_CODE 77
  TIMEOUT 300
  RUN_SERIAL TRUE
  LABELS "netns")
# Hot standby across three namespace hosts: the primary fusion killed, every frame recorded;
# domain 165.
add_test(NAME failover_hosts_netns
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/failover_hosts.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 165)
set_tests_properties(failover_hosts_netns PROPERTIES
  SKIP_RETURN_CODE 77
  TIMEOUT 300
  RUN_SERIAL TRUE
  LABELS "netns")
# Host b's link down for 5 s mid-stream: no restart, frames flow again, the gap reported;
# domain 166.
add_test(NAME link_down_netns
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/link_down.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 166)
set_tests_properties(link_down_netns PROPERTIES
  SKIP_RETURN_CODE 77
  TIMEOUT 300
  RUN_SERIAL TRUE
  LABELS "netns")
# The real-data trial across five namespace hosts (scaling; fusion; wrapping shard 1 on Cyclone;
# shard 2 and fibres on Fast DDS; recorder and viewer), lossless: every frame fused, every
# muscle's lines every frame, the .mot identical to a single-host run; domains 167 and 168.
add_test(NAME five_hosts_netns
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/five_hosts.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 167 ${MSK_DATA_ROOT})
set_tests_properties(five_hosts_netns PROPERTIES
  SKIP_RETURN_CODE 77
  TIMEOUT 1500
  RUN_SERIAL TRUE
  LABELS "netns;real-data")
# msk-analyze sharded over two namespace hosts writes the tables of a single-host run, byte for
# byte (the phantom's walk; MSK_ANALYZE_REAL_DATA=1: the real-data trial); domains 181 and 182.
add_test(NAME analyze_hosts_netns
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/analyze_hosts.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 181 ${MSK_DATA_ROOT})
set_tests_properties(analyze_hosts_netns PROPERTIES
  SKIP_RETURN_CODE 77
  TIMEOUT 600
  RUN_SERIAL TRUE
  LABELS "netns")
