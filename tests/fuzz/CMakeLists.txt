# Fuzz harnesses of every reader of user input (tests/fuzz/README.md). Each harness is one
# LLVMFuzzerTestOneInput; it is built twice:
#   <name>_replay   (every build, label fuzz) runs the harness over the seeds and the kept
#                   regression inputs of regressions/<name>/: every finding once fixed stays fixed;
#   <name>_fuzzer   (-DCOSTATE_FUZZ=ON with clang) the libFuzzer engine, run by scripts/fuzz.
set(fuzz_harnesses model_file data_table centreline_csv segment_track solution_csv summary_json)

# The hand-written Dadebo model that the solution reader reads for.
add_library(costate_fuzz_fixture MODULE ${PROJECT_SOURCE_DIR}/tests/plugin/fixtures/dadebo.c)
target_link_libraries(costate_fuzz_fixture PRIVATE costate::abi m)
set_target_properties(costate_fuzz_fixture PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden C_STANDARD 99)

# Each harness links only the library of its reader: GiNaC (through costate::symbolic) keeps static
# tables that a sanitizer build must suppress, which only costate::symbolic's programs do.
set(fuzz_library_model_file costate::symbolic)
set(fuzz_library_data_table costate::plugin)
set(fuzz_library_centreline_csv costate::roads)
set(fuzz_library_segment_track costate::roads)
set(fuzz_library_solution_csv costate::plugin)
set(fuzz_library_summary_json costate::run)

function(costate_fuzz_target target harness)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ${fuzz_library_${harness}})
  target_compile_definitions(${target} PRIVATE COSTATE_FUZZ_FIXTURE="$<TARGET_FILE:costate_fuzz_fixture>")
  add_dependencies(${target} costate_fuzz_fixture)
endfunction()

set(seeds_model_file ${PROJECT_SOURCE_DIR}/examples ${PROJECT_SOURCE_DIR}/tests/literature/problems)
set(seeds_segment_track ${PROJECT_SOURCE_DIR}/examples/tracks)
set(seeds_data_table ${CMAKE_CURRENT_SOURCE_DIR}/seeds/data_table)
set(seeds_centreline_csv ${CMAKE_CURRENT_SOURCE_DIR}/seeds/centreline_csv)
set(seeds_solution_csv ${CMAKE_CURRENT_SOURCE_DIR}/seeds/solution_csv)
set(seeds_summary_json ${CMAKE_CURRENT_SOURCE_DIR}/seeds/summary_json)

foreach(name IN LISTS fuzz_harnesses)
  add_executable(fuzz_${name}_replay fuzz_${name}.cpp replay_main.cpp)
  costate_fuzz_target(fuzz_${name}_replay ${name})
  set(inputs ${seeds_${name}})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  add_test(NAME fuzz_${name}_regressions COMMAND fuzz_${name}_replay ${inputs})
  set_tests_properties(fuzz_${name}_regressions PROPERTIES LABELS fuzz TIMEOUT 600)
  if(COSTATE_FUZZ)
    add_executable(fuzz_${name}_fuzzer fuzz_${name}.cpp)
    costate_fuzz_target(fuzz_${name}_fuzzer ${name})
    target_compile_options(fuzz_${name}_fuzzer PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name}_fuzzer PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
