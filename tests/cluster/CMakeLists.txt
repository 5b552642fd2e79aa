# Running one study on many machines: shards, merge and MPI (label cluster).
add_library(ss_cluster_test_fixture STATIC cluster_fixture.cpp)
target_link_libraries(ss_cluster_test_fixture PUBLIC ss_execute_test_fixture ss_results PRIVATE fmt::fmt)

ss_add_test(test_cluster_shard_plan SOURCES shard_plan_test.cpp LIBS ss_spec ss_execute_test_fixture LABELS cluster)
ss_add_test(test_cluster_merge_cli SOURCES merge_cli_test.cpp LIBS ss_cluster_test_fixture fmt::fmt LABELS cluster)
# mpirun with 3 ranks on this machine (--oversubscribe: more ranks than cores). Under
# LeakSanitizer (the asan-ubsan preset) every rank reports Open MPI's own allocations that
# MPI_Finalize does not free; lsan-mpi.supp names those libraries, and the full unwinder lets a
# report reach their frames (the fast one stops inside Open MPI's components). In other builds
# the variable is not read.
ss_add_test(test_cluster_mpi SOURCES mpi_test.cpp LIBS ss_cluster_test_fixture ss_mpi fmt::fmt LABELS cluster
            ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan-mpi.supp:fast_unwind_on_malloc=0:print_suppressions=0")
target_compile_definitions(test_cluster_mpi PRIVATE MPIEXEC_EXECUTABLE="${MPIEXEC_EXECUTABLE}")

# A real single-node Slurm started by the script (as root): the job array, the dependent merge
# job and the MPI job of examples/slurm/ give the one-machine store. About 40 s.
add_test(NAME test_cluster_slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:stancesweep> ${PROJECT_SOURCE_DIR}
                                         ${MPIEXEC_EXECUTABLE})
set_tests_properties(test_cluster_slurm PROPERTIES LABELS "cluster;slow" TIMEOUT 900)
