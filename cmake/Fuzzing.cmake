# libFuzzer targets. Built only with -DMWD_FUZZ=ON and clang (preset "fuzz");
# each becomes a ctest test labelled "fuzz" that runs for MWD_FUZZ_SECONDS.
set(MWD_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzzer runs under ctest")
if(MWD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MWD_FUZZ needs clang (use the 'fuzz' preset)")
  endif()
  add_custom_target(fuzzers)
endif()

# mwd_add_fuzzer(NAME SOURCES src... LIBS lib... [SEEDS file...]): SEEDS start the corpus.
function(mwd_add_fuzzer name)
  if(NOT MWD_FUZZ)
    return()
  endif()
  cmake_parse_arguments(F "" "" "SOURCES;LIBS;SEEDS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  add_dependencies(fuzzers ${name})
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/${name}_corpus)
  file(MAKE_DIRECTORY ${corpus})
  if(F_SEEDS)
    file(COPY ${F_SEEDS} DESTINATION ${corpus})
  endif()
  add_test(NAME fuzz.${name}
           COMMAND ${name} -max_total_time=${MWD_FUZZ_SECONDS} -timeout=5 -rss_limit_mb=1024
                   -print_final_stats=1 ${corpus})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 600)
endfunction()
