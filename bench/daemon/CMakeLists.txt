# pipeline_bench.py (run by hand: see README) drives the real daemon; this is its yardstick.
add_executable(wakeup_floor wakeup_floor.cpp)
find_package(Threads REQUIRED)
target_link_libraries(wakeup_floor PRIVATE Threads::Threads)
# The pipeline's hand-off mechanisms side by side: flag + futex against mutex +
# condition variable, seqlock against mutex (figures, not a test).
add_executable(handoff_bench handoff_bench.cpp)
target_link_libraries(handoff_bench PRIVATE Threads::Threads)
# The benchmark's display client: reads the socket far faster than Python can.
add_executable(display_reader display_reader.cpp)
# JsonWriter's fast number path against std::to_chars (byte-identical output).
add_executable(json_number_check json_number_check.cpp)
target_link_libraries(json_number_check PRIVATE mwd_text)
