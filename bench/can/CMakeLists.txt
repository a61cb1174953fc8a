# CAN link throughput: can_bench_report prints the theoretical maxima and the
# figures measured on vcan by run_can_bench.sh (see its header).
add_executable(can_bench_report can_bench_report.cpp)
target_include_directories(can_bench_report PRIVATE ${PROJECT_SOURCE_DIR})
