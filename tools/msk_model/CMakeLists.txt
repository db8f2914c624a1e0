# Where a model comes from (bundle, manifest, mesh file, .osim, the phantom): a library for
# msk-model and msk-analyze --in-process.
add_library(msk_model_sources sources.cpp)
target_include_directories(msk_model_sources PUBLIC include)
target_link_libraries(msk_model_sources PUBLIC msk::model PRIVATE msk::atlas msk::io msk_warnings)

find_package(CLI11 REQUIRED)
add_executable(msk-model main.cpp inspect.cpp publish.cpp receive.cpp)
target_link_libraries(msk-model PRIVATE msk_model_sources msk::atlas msk::model_bus msk::io msk::geometry msk::bus msk::cli msk::runtime msk_warnings)

msk_program(msk-model)
