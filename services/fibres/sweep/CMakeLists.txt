# msk-fibres-sweep: joint sweeps, embedded in the deformed surface or in kinematic mode (CSV, SVG, seed 001 Table 2).
find_package(CLI11 REQUIRED)
add_executable(msk-fibres-sweep main.cpp embedded_sweep.cpp)
target_link_libraries(msk-fibres-sweep PRIVATE msk::fibres msk::wrapping msk::atlas msk::io CLI11::CLI11 msk_warnings)
msk_program(msk-fibres-sweep)
