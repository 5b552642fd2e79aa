cmake_minimum_required(VERSION 3.25)
project(StanceSweep VERSION 0.1.0 DESCRIPTION "Parallel, resumable standing-balance perturbation sweeps" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(StanceSweepOptions)
include(StanceSweepDependencies)

# The reference models and OpenSim values live beside the project, never inside it.
set(STANCESWEEP_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH
    "Folder holding models/opensim-models and reference/opensim (test inputs only)")

# Data flows one way: core (science) <- results (store) <- runner (plan, execution, CLI).
add_subdirectory(core)
add_subdirectory(results)
add_subdirectory(runner)
add_subdirectory(tools)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

install(TARGETS stancesweep RUNTIME DESTINATION bin)
install(DIRECTORY models/ DESTINATION share/stancesweep/models)
install(DIRECTORY examples/ DESTINATION share/stancesweep/examples)
install(DIRECTORY schemas/ DESTINATION share/stancesweep/schemas)
