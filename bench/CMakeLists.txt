# Tests and benchmarks may include any of the project's headers (tests/support too);
# the libraries themselves see only what they link (cmake/ExportHeaders.cmake).
include_directories(${PROJECT_SOURCE_DIR})
find_package(benchmark REQUIRED)
add_executable(core_bench core_bench.cpp)
target_link_libraries(core_bench PRIVATE mwd::core mwd_test_support benchmark::benchmark)
add_subdirectory(can)
add_subdirectory(modbus)
add_subdirectory(daemon)
add_subdirectory(vector)
add_subdirectory(record)
add_subdirectory(calibration)
