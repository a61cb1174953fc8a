find_package(GTest REQUIRED)
include(GoogleTest)

# Where the tests find the paper's tables and other data.
set(MWD_DATA_DIR ${PROJECT_SOURCE_DIR}/data)

add_executable(unit_tests
  unit/angles_test.cpp
  unit/calibration_test.cpp
  unit/survey_test.cpp
  unit/trig_polynomial_test.cpp
  unit/sweep_collector_test.cpp
  unit/reference_azimuth_test.cpp
  unit/compensator_test.cpp
  unit/frame_processor_test.cpp
  unit/paper_reproduction_test.cpp
  unit/csv_table_test.cpp
  unit/minimum_curvature_test.cpp
)
target_link_libraries(unit_tests PRIVATE mwd::core mwdctl_lib mwd_test_support GTest::gtest_main)
target_compile_definitions(unit_tests PRIVATE MWD_DATA_DIR="${MWD_DATA_DIR}")
gtest_discover_tests(unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Allocation counting replaces the global operator new: its own binary.
add_executable(allocation_tests unit/per_frame_allocation_test.cpp)
target_link_libraries(allocation_tests PRIVATE mwd::core mwd_test_support GTest::gtest_main)
gtest_discover_tests(allocation_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_library(mwd_test_support STATIC support/synthetic_tool.cpp)
target_include_directories(mwd_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mwd_test_support PUBLIC mwd::core)

# The command-line tool, run as a user would.
add_test(NAME cli.mwdctl_fit
         COMMAND ${CMAKE_COMMAND} -E env MWDCTL=$<TARGET_FILE:mwdctl> DATA=${MWD_DATA_DIR}
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mwdctl_fit_test.sh)
set_tests_properties(cli.mwdctl_fit PROPERTIES LABELS unit)

# The package-list check's scanner and probe (scripts/package_check); the
# check itself, in a clean Debian tree, runs in scripts/test before the build.
add_test(NAME package_check.scanner
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package_check/package_check_test.sh)
set_tests_properties(package_check.scanner PROPERTIES LABELS unit TIMEOUT 60)

# Tool links: unit tests of the wire codecs, and end-to-end tests against
# mwd-sim on real vcan (natively or in User-Mode Linux) and real ptys.
add_subdirectory(drivers/can)
add_subdirectory(drivers/modbus)
add_subdirectory(daemon)
add_subdirectory(integration)
add_subdirectory(package)
add_subdirectory(plc)
add_subdirectory(geo)
add_subdirectory(vector)
add_subdirectory(station)
add_subdirectory(survey_log)
add_subdirectory(record)
add_subdirectory(regress)
add_subdirectory(record_import)
add_subdirectory(web)
add_subdirectory(web_browser)
add_subdirectory(uplink)
