# The figures table of the vector interference model (not a Google Benchmark:
# a plain program printing measured values beside the issue's targets).
add_executable(vector_figures vector_figures.cpp)
target_link_libraries(vector_figures PRIVATE mwd::core mwd_sim mwd_csv_table nlohmann_json::nlohmann_json)
target_compile_definitions(vector_figures PRIVATE MWD_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
