# Benchmarks: one JSON object per line on stdout (docs/benchmarks.md).
# Run them with scripts/bench <suite>; CI runs each in --quick mode as a correctness test.
add_subdirectory(bus)
add_subdirectory(mesh_io)
add_subdirectory(scaling)
add_subdirectory(fusion)
add_subdirectory(wrapping)
add_subdirectory(fibres)
add_subdirectory(pipeline)
add_subdirectory(analyze)
if(TARGET msk_recorder_node)  # services/recorder/node: the Recorder and Player
  add_subdirectory(recorder)
endif()
if(TARGET msk_viewer_node)  # services/viewer/node: the bridge and its server
  add_subdirectory(viewer)
endif()
