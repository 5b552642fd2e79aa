# Google Benchmark programs (built with the project, run by hand).
find_package(benchmark CONFIG REQUIRED)

# Commit rate of the results store: build/tools/bench/store_commit_bench
add_executable(store_commit_bench store_commit_bench.cpp)
target_link_libraries(store_commit_bench PRIVATE ss_results benchmark::benchmark fmt::fmt)

# Tasks per second of the runner and its writer with the dry physics: build/tools/bench/scheduler_bench
add_executable(scheduler_bench scheduler_bench.cpp)
target_link_libraries(scheduler_bench PRIVATE ss_execute ss_study_settings benchmark::benchmark fmt::fmt spdlog::spdlog)
target_compile_definitions(scheduler_bench PRIVATE STANCESWEEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Wall time, steps and microseconds per realization of one perturbation simulation, Hill / SRS /
# no muscles (docs/performance.md, "Simulation speed"): build/tools/bench/simulation_bench
add_executable(simulation_bench simulation_bench.cpp)
target_link_libraries(simulation_bench PRIVATE ss_optimize ss_simulate fmt::fmt)
target_compile_definitions(simulation_bench PRIVATE STANCESWEEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The refinement rule replayed on recorded S(D) profiles: simulations asked for, their recorded
# cost and the refined overall stability's error (docs/performance.md): build/tools/bench/refinement_replay
add_executable(refinement_replay refinement_replay.cpp)
target_link_libraries(refinement_replay PRIVATE ss_refine fmt::fmt)
