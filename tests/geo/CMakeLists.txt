# geo/: UTM grid convergence (GeographicLib) and the site's inputs.
add_executable(geo_tests grid_convergence_test.cpp)
target_link_libraries(geo_tests PRIVATE mwd_geo GTest::gtest_main)
gtest_discover_tests(geo_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
