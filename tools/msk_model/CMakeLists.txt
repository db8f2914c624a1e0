find_package(CLI11 REQUIRED)
add_executable(msk-model main.cpp inspect.cpp publish.cpp receive.cpp sources.cpp)
target_link_libraries(msk-model PRIVATE msk::atlas msk::model msk::io msk::geometry msk::bus msk::cli msk::runtime msk_warnings)

msk_program(msk-model)
