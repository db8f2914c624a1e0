add_subdirectory(bus_demo)
add_subdirectory(msk_model)
add_subdirectory(msk_launch)
add_subdirectory(msk_analyze)
