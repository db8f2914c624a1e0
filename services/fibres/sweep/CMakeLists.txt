# msk-fibres-sweep: joint sweeps in kinematic mode (CSV, SVG, seed 001 Table 2).
find_package(CLI11 REQUIRED)
add_executable(msk-fibres-sweep main.cpp)
target_link_libraries(msk-fibres-sweep PRIVATE msk::fibres msk::wrapping msk::atlas msk::io CLI11::CLI11 msk_warnings)
msk_program(msk-fibres-sweep)
