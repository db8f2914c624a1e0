find_package(CLI11 REQUIRED)
add_executable(msk-bus-demo main.cpp)
target_link_libraries(msk-bus-demo PRIVATE msk::bus msk::cli msk_warnings)
msk_program(msk-bus-demo)
