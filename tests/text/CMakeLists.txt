# text/: the JSON writer, its numbers and the UTC formatter.
add_executable(text_tests json_writer_test.cpp json_number_test.cpp utc_time_test.cpp)
target_link_libraries(text_tests PRIVATE mwd_text nlohmann_json::nlohmann_json GTest::gtest_main)
gtest_discover_tests(text_tests TEST_PREFIX "text." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
