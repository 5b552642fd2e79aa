# Fuzz targets over every parser of user input (docs/fuzzing.md). Each entry point
# (fuzz_NAME.cpp) is built twice: with clang and libFuzzer in the fuzz preset
# (STANCESWEEP_FUZZ), where CTest runs it for a bounded time (labels fuzz and slow);
# and, in every other build, into test_fuzz_replay_NAME, which feeds it every seed
# and every input of regressions/NAME (each input a fuzzer once crashed on).
set(SS_FUZZ_TARGETS spec osim json store)
set(SS_FUZZ_LIBS_spec ss_spec)
set(SS_FUZZ_LIBS_osim ss_model)
set(SS_FUZZ_LIBS_json ss_json_inputs)
set(SS_FUZZ_LIBS_store ss_results)
# Seeds beyond corpus/NAME: the examples and the bundled model, read where they are.
set(SS_FUZZ_SEEDS_spec ${PROJECT_SOURCE_DIR}/examples)
set(SS_FUZZ_SEEDS_osim ${PROJECT_SOURCE_DIR}/models)
set(STANCESWEEP_FUZZ_SECONDS 60 CACHE STRING "How long CTest runs each fuzz target (s)")
# A fixed seed makes CTest's runs a repeatable regression check (a faster machine goes further
# along the same sequence of mutations); exploration runs by hand use fresh seeds (docs/fuzzing.md).
set(STANCESWEEP_FUZZ_SEED 1 CACHE STRING "libFuzzer -seed of CTest's fuzz runs")

# The specification's section and key names, from the schema, as a libFuzzer dictionary.
file(READ ${PROJECT_SOURCE_DIR}/schemas/sweep.schema.json schema)
string(REGEX MATCHALL "\"[A-Za-z_]+\" *: *{" schema_names "${schema}")
list(TRANSFORM schema_names REPLACE "^(\"[A-Za-z_]+\").*" "\\1")
list(REMOVE_DUPLICATES schema_names)
list(JOIN schema_names "\n" schema_names)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/spec.dict "${schema_names}\n\"--set \"\n\"=\"\n\"[[\"\n\"]]\"\n\"nan\"\n\"inf\"\n\"1e308\"\n")

add_library(ss_fuzz_input STATIC fuzz_input.cpp)
target_link_libraries(ss_fuzz_input PUBLIC ss_model stancesweep_flags)
target_compile_definitions(ss_fuzz_input PRIVATE STANCESWEEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(STANCESWEEP_FUZZ)
  add_custom_target(fuzzers)
endif()

foreach(name IN LISTS SS_FUZZ_TARGETS)
  set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${SS_FUZZ_SEEDS_${name}})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  if(STANCESWEEP_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE ss_fuzz_input ${SS_FUZZ_LIBS_${name}})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzzers fuzz_${name})
    # New inputs go to the build folder's corpus (the first folder); crashes to crashes/.
    set(work ${CMAKE_CURRENT_BINARY_DIR}/${name})
    file(MAKE_DIRECTORY ${work}/corpus ${work}/crashes)
    set(dict)
    if(name STREQUAL "spec")
      set(dict -dict=${CMAKE_CURRENT_BINARY_DIR}/spec.dict)
    endif()
    add_test(NAME fuzz_${name}
             COMMAND fuzz_${name} -seed=${STANCESWEEP_FUZZ_SEED} -max_total_time=${STANCESWEEP_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
                     -artifact_prefix=${work}/crashes/ ${dict} ${work}/corpus ${inputs})
    math(EXPR timeout "${STANCESWEEP_FUZZ_SECONDS} + 120")
    set_tests_properties(fuzz_${name} PROPERTIES LABELS "fuzz;slow" TIMEOUT ${timeout}
                         ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
  else()
    add_executable(replay_fuzz_${name} fuzz_${name}.cpp replay_main.cpp)
    target_link_libraries(replay_fuzz_${name} PRIVATE ss_fuzz_input ${SS_FUZZ_LIBS_${name}})
    add_test(NAME test_fuzz_replay_${name} COMMAND replay_fuzz_${name} ${inputs})
  endif()
endforeach()
