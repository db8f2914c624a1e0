add_subdirectory(bus_demo)
