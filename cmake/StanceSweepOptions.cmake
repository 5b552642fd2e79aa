# Compiler settings shared by every StanceSweep target.

# Debian's libSimTK is built without NDEBUG and State's layout depends on it, so
# optimised builds keep assertions on (core/common/simbody.h explains).
foreach(config RELEASE RELWITHDEBINFO MINSIZEREL)
  string(REPLACE "-DNDEBUG" "" CMAKE_CXX_FLAGS_${config} "${CMAKE_CXX_FLAGS_${config}}")
  string(REPLACE "-DNDEBUG" "" CMAKE_C_FLAGS_${config} "${CMAKE_C_FLAGS_${config}}")
endforeach()
# -O2 as Debian builds its libraries: GCC 12 at -O3 reports false -Wstringop-overflow
# and -Wmaybe-uninitialized warnings inside fmt 9 and nlohmann-json headers.
string(REPLACE "-O3" "-O2" CMAKE_CXX_FLAGS_RELEASE "${CMAKE_CXX_FLAGS_RELEASE}")
string(REPLACE "-O3" "-O2" CMAKE_C_FLAGS_RELEASE "${CMAKE_C_FLAGS_RELEASE}")
option(STANCESWEEP_WERROR "Treat warnings as errors" OFF)
set(STANCESWEEP_SANITIZE "" CACHE STRING "Sanitizers: empty, 'address,undefined' or 'thread'")

add_library(stancesweep_flags INTERFACE)
target_compile_options(stancesweep_flags INTERFACE -Wall -Wextra)
if(STANCESWEEP_WERROR)
  target_compile_options(stancesweep_flags INTERFACE -Werror)
endif()
if(STANCESWEEP_SANITIZE)
  target_compile_options(stancesweep_flags INTERFACE -fsanitize=${STANCESWEEP_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(stancesweep_flags INTERFACE -fsanitize=${STANCESWEEP_SANITIZE})
endif()
# The fuzz targets (tests/fuzz, docs/fuzzing.md): libFuzzer is clang's, and every
# StanceSweep object gets its coverage instrumentation so the fuzzers see our branches.
option(STANCESWEEP_FUZZ "Build the libFuzzer targets only (clang; the fuzz preset)" OFF)
if(STANCESWEEP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "STANCESWEEP_FUZZ needs clang: cmake --preset fuzz")
  endif()
  target_compile_options(stancesweep_flags INTERFACE -fsanitize=fuzzer-no-link)
endif()
# Headers include from the project root: #include "core/model/model.h".
target_include_directories(stancesweep_flags INTERFACE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
