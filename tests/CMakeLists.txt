find_package(GTest REQUIRED)
# Tests and benchmarks may include any of the project's headers (tests/support too);
# the libraries themselves see only what they link (cmake/ExportHeaders.cmake).
include_directories(${PROJECT_SOURCE_DIR})
include(GoogleTest)

# Where the tests find the paper's tables and other data.
set(MWD_DATA_DIR ${PROJECT_SOURCE_DIR}/data)

add_library(mwd_test_support STATIC support/synthetic_tool.cpp)
target_include_directories(mwd_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mwd_test_support PUBLIC mwd::core)

# The package-list check's scanner and probe (scripts/package_check); the
# check itself, in a clean Debian tree, runs in scripts/test before the build.
add_test(NAME package_check.scanner
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package_check/package_check_test.sh)
set_tests_properties(package_check.scanner PROPERTIES LABELS unit TIMEOUT 60)

# The layering of docs/layers.md: every include of the tree, and the helpers
# that must be defined once, by symbol, in this build's objects (exact in the
# Debug build of the sanitizers, where no static function is inlined away).
add_test(NAME layers.includes COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-layers)
add_test(NAME layers.defined_once
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-layers --only-objects --objects ${PROJECT_BINARY_DIR})
set_tests_properties(layers.includes layers.defined_once PROPERTIES LABELS unit TIMEOUT 120)

# Named as the source tree is: tests/core for core/, tests/daemon/plc for
# daemon/plc/, tests/tools/mwdctl for tools/mwdctl/, ... The tool links'
# tests run mwd-sim on real vcan (natively or in User-Mode Linux) and ptys;
# integration/, regress/, package/ and web_browser/ run the programs whole.
add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(text)
add_subdirectory(tools/mwdctl)
add_subdirectory(tools/mwd-sim)
add_subdirectory(drivers/can)
add_subdirectory(drivers/modbus)
add_subdirectory(daemon)
add_subdirectory(integration)
add_subdirectory(package)
add_subdirectory(geo)
add_subdirectory(survey_log)
add_subdirectory(record)
add_subdirectory(regress)
add_subdirectory(record_import)
add_subdirectory(web)
add_subdirectory(web_browser)
add_subdirectory(uplink)
