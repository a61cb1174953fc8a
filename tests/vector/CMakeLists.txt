# The vector interference model (hard-iron bias by least squares), against synthetic truth and the paper.
add_executable(vector_model_tests vector_model_test.cpp)
target_link_libraries(vector_model_tests PRIVATE mwd::core mwd_test_support GTest::gtest_main)
target_compile_definitions(vector_model_tests PRIVATE MWD_DATA_DIR="${MWD_DATA_DIR}")
gtest_discover_tests(vector_model_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# mwdctl vector, run as a user would.
add_test(NAME cli.mwdctl_vector
         COMMAND ${CMAKE_COMMAND} -E env MWDCTL=$<TARGET_FILE:mwdctl> DATA=${MWD_DATA_DIR}
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/mwdctl_vector_test.sh)
set_tests_properties(cli.mwdctl_vector PROPERTIES LABELS unit)

# The vector model inside the per-frame processor (vector reference mode, joint solve, QC).
add_executable(vector_mode_tests vector_mode_test.cpp)
target_link_libraries(vector_mode_tests PRIVATE mwd::core mwd_test_support GTest::gtest_main)
gtest_discover_tests(vector_mode_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
