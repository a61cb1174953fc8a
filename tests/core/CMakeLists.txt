# core/: one test file per module (NAME_test.cpp for core/NAME.cpp), the
# paper's tables reproduced, and synthetic data of known truth.
add_executable(core_tests
  angles_test.cpp
  calibration_test.cpp
  survey_test.cpp
  trig_polynomial_test.cpp
  sweep_collector_test.cpp
  reference_azimuth_test.cpp
  compensator_test.cpp
  config_problem_test.cpp
  correction_rule_test.cpp
  fit_status_test.cpp
  frame_processor_test.cpp
  paper_reproduction_test.cpp
  minimum_curvature_test.cpp
  geomagnetic_model_test.cpp
  field_overrides_test.cpp
  survey_qc_test.cpp
  sweep_fit_test.cpp
  sweep_frames_test.cpp
  vector_tracker_test.cpp
  sensor_model_test.cpp
  station_survey_test.cpp
  crc16_test.cpp
  crc32_test.cpp
  tool_calibration_test.cpp
  stand_fit_test.cpp
  tumble_fit_test.cpp
  normal_gravity_test.cpp
)
# paper_reproduction_test runs mwdctl fit's own reader and fit on the paper's tables.
target_link_libraries(core_tests PRIVATE mwd::core mwd_wmm_embedded mwd_test_support mwdctl_lib GTest::gtest_main)
target_compile_definitions(core_tests PRIVATE MWD_DATA_DIR="${MWD_DATA_DIR}")
gtest_discover_tests(core_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Allocation counting replaces the global operator new: its own binary.
add_executable(allocation_tests per_frame_allocation_test.cpp)
target_link_libraries(allocation_tests PRIVATE mwd::core mwd_test_support GTest::gtest_main)
gtest_discover_tests(allocation_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The vector interference model (hard-iron bias by least squares), against synthetic truth and the paper.
add_executable(vector_model_tests vector_model_test.cpp)
target_link_libraries(vector_model_tests PRIVATE mwd::core mwd_test_support mwd_csv_table GTest::gtest_main)
target_compile_definitions(vector_model_tests PRIVATE MWD_DATA_DIR="${MWD_DATA_DIR}")
gtest_discover_tests(vector_model_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The vector model inside the per-frame processor (vector reference mode, joint solve, QC).
add_executable(vector_mode_tests vector_mode_test.cpp)
target_link_libraries(vector_mode_tests PRIVATE mwd::core mwd_test_support GTest::gtest_main)
gtest_discover_tests(vector_mode_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The still/command detector of station surveys, against frames of known truth.
add_executable(station_tests station_detector_test.cpp)
target_link_libraries(station_tests PRIVATE mwd::core GTest::gtest_main)
gtest_discover_tests(station_tests TEST_PREFIX "station." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
