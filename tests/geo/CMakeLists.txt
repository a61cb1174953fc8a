# The site's reference field: WMM2025 against NOAA's published values, the
# IFR overrides, and UTM grid convergence.
add_executable(geo_tests
  geomagnetic_model_test.cpp
  field_overrides_test.cpp
  grid_convergence_test.cpp
  field_command_test.cpp
)
target_link_libraries(geo_tests PRIVATE mwd::core mwd_geo mwd_wmm_embedded mwdctl_lib GTest::gtest_main)
target_compile_definitions(geo_tests PRIVATE MWD_DATA_DIR="${MWD_DATA_DIR}")
gtest_discover_tests(geo_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# mwdctl field as a user runs it, against one published test value.
add_test(NAME cli.mwdctl_field
         COMMAND ${CMAKE_COMMAND} -E env MWDCTL=$<TARGET_FILE:mwdctl> DATA=${MWD_DATA_DIR}
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/mwdctl_field_test.sh)
set_tests_properties(cli.mwdctl_field PROPERTIES LABELS unit)
