# pipeline_bench.py (run by hand: see README) drives the real daemon; this is its yardstick.
add_executable(wakeup_floor wakeup_floor.cpp)
find_package(Threads REQUIRED)
target_link_libraries(wakeup_floor PRIVATE Threads::Threads)
