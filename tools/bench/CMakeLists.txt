# Google Benchmark programs (built with the project, run by hand).
find_package(benchmark CONFIG REQUIRED)

# Commit rate of the results store: build/tools/bench/store_commit_bench
add_executable(store_commit_bench store_commit_bench.cpp)
target_link_libraries(store_commit_bench PRIVATE ss_results benchmark::benchmark fmt::fmt)
