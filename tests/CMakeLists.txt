# A fuzzing build (the fuzz preset, clang) holds the fuzz targets only.
if(STANCESWEEP_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# Tests read reference inputs from ../shared; they never copy them.
set(SS_TEST_DEFINES
    STANCESWEEP_SHARED_DIR="${STANCESWEEP_SHARED_DIR}"
    STANCESWEEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STANCESWEEP_EXECUTABLE="$<TARGET_FILE:stancesweep>")

add_library(ss_test_support STATIC support/test_paths.cpp support/reference_csv.cpp)
target_link_libraries(ss_test_support PUBLIC stancesweep_flags GTest::gtest fmt::fmt)
target_compile_definitions(ss_test_support PUBLIC ${SS_TEST_DEFINES})

# ss_add_test(NAME SOURCES... LIBS ... [LABELS ...])
function(ss_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS;ENVIRONMENT" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ss_test_support GTest::gtest_main ${T_LIBS})
  add_dependencies(${name} stancesweep)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}" ENVIRONMENT "${T_ENVIRONMENT}")
endfunction()

# The rooms' include rules (docs/architecture.md), read from the source tree.
ss_add_test(test_include_rules SOURCES include_rules_test.cpp)

add_subdirectory(core)
add_subdirectory(results)
add_subdirectory(runner)
add_subdirectory(cluster)
add_subdirectory(fuzz)
