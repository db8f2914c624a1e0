find_package(CLI11 REQUIRED)
add_executable(msk-bus-demo main.cpp)
target_link_libraries(msk-bus-demo PRIVATE msk::bus CLI11::CLI11 msk_warnings)
