cmake_minimum_required(VERSION 3.25)
project(msk_pipeline VERSION 0.1.0 LANGUAGES C CXX)

# Patient-specific fibre-based muscle modelling pipeline on a DDS bus.
# See docs/architecture.md for the architecture and README.md for the commands.

option(MSK_WITH_CYCLONE "Build the Eclipse Cyclone DDS backend" ON)
option(MSK_WITH_FASTDDS "Build the eProsima Fast DDS backend" ON)
option(MSK_WERROR "Treat warnings as errors" OFF)
set(MSK_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined (empty: none)")
option(MSK_BUILD_TESTS "Build the tests" ON)
option(MSK_BUILD_BENCH "Build the benchmarks" ON)
option(MSK_FUZZ "Build the libFuzzer targets (clang only; adds -fsanitize=fuzzer-no-link everywhere)" OFF)

if(NOT MSK_WITH_CYCLONE AND NOT MSK_WITH_FASTDDS)
  message(FATAL_ERROR "enable at least one DDS backend (MSK_WITH_CYCLONE / MSK_WITH_FASTDDS)")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
# RelWithDebInfo carries line tables only (-g1, after the build type's -g): backtraces and
# profiles still name functions and lines, while a heavy translation unit (the deformation)
# compiles 29 % faster and its object is 7 times smaller than with full -g. For variables in
# a debugger: -DMSK_LINE_TABLES_ONLY=OFF or CMAKE_BUILD_TYPE=Debug.
option(MSK_LINE_TABLES_ONLY "RelWithDebInfo with line tables only (-g1)" ON)
if(MSK_LINE_TABLES_ONLY)
  add_compile_options($<$<CONFIG:RelWithDebInfo>:-g1>)
endif()

# Warnings for our own code only (generated vendor code is compiled with -w).
add_library(msk_warnings INTERFACE)
# Options structs are built with designated initialisers that rely on defaulted members,
# which -Wmissing-field-initializers (part of -Wextra) would flag.
target_compile_options(msk_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-missing-field-initializers
  $<$<BOOL:${MSK_WERROR}>:-Werror>)

if(MSK_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
elseif(MSK_SANITIZE)
  add_compile_options(-fsanitize=${MSK_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${MSK_SANITIZE})
endif()

find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_package(Threads REQUIRED)
if(MSK_WITH_CYCLONE)
  find_package(CycloneDDS REQUIRED)
  find_program(MSK_IDLC idlc REQUIRED)
endif()
# Fast CDR also reads and writes CDR without DDS (libs/cdr), with either vendor on the bus.
find_package(fastcdr REQUIRED)
if(MSK_WITH_FASTDDS)
  find_package(fastrtps REQUIRED)
  find_program(MSK_FASTDDSGEN fastddsgen REQUIRED)
endif()

include(cmake/MskWire.cmake)
include(cmake/MskProgram.cmake)

add_subdirectory(libs/process)
add_subdirectory(libs/timing)
add_subdirectory(libs/geometry)
add_subdirectory(libs/io)
add_subdirectory(libs/security)
add_subdirectory(libs/kinematics)
add_subdirectory(libs/mcap)
add_subdirectory(libs/bus)
add_subdirectory(libs/cdr)
add_subdirectory(libs/cli)
add_subdirectory(libs/runtime)
add_subdirectory(libs/deploy)
add_subdirectory(libs/prototext)
add_subdirectory(libs/model)
add_subdirectory(libs/model_bus)
add_subdirectory(libs/atlas)
add_subdirectory(services/scaling)
add_subdirectory(services/fusion)
add_subdirectory(services/wrapping)
add_subdirectory(services/fibres)
add_subdirectory(services/recorder)
add_subdirectory(services/viewer)
add_subdirectory(tools)

include(cmake/MskPackage.cmake)

if(MSK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
  add_subdirectory(tests/unit)
endif()
if(MSK_FUZZ)
  add_subdirectory(fuzz)
  add_subdirectory(tests/leaks)
endif()
if(MSK_BUILD_BENCH)
  add_subdirectory(bench)
endif()
