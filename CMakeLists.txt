cmake_minimum_required(VERSION 3.25)
project(mwdd VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Real-time MWD survey service with magnetic-interference compensation")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(MWD_WERROR   "Treat compiler warnings as errors" OFF)
option(MWD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MWD_BENCH    "Build the Google Benchmark programs in bench/" ON)
option(MWD_FUZZ     "Build libFuzzer targets (needs clang)" OFF)

include(cmake/Warnings.cmake)
include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(libmodbus REQUIRED IMPORTED_TARGET libmodbus>=3.1.6)
include(cmake/Fuzzing.cmake)

add_subdirectory(core)
add_subdirectory(geo)
add_subdirectory(survey_log)
add_subdirectory(drivers)
add_subdirectory(record)
add_subdirectory(tools/mwdctl)
add_subdirectory(tools/mwd-sim)
add_subdirectory(daemon)
add_subdirectory(web)
add_subdirectory(uplink)

enable_testing()
add_subdirectory(tests)
if(MWD_BENCH)
  add_subdirectory(bench)
endif()

include(cmake/Packaging.cmake)
