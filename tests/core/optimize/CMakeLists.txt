add_library(ss_optimize_fixture STATIC stance_fixture.cpp)
target_link_libraries(ss_optimize_fixture PUBLIC ss_optimize PRIVATE ss_test_support)
ss_add_test(test_optimize SOURCES standing_equilibrium_test.cpp LIBS ss_optimize)
ss_add_test(test_static_optimization SOURCES static_optimization_test.cpp LIBS ss_optimize_fixture fmt::fmt
            Threads::Threads LABELS concurrency)
ss_add_test(test_optimize_convergence SOURCES convergence_test.cpp LIBS ss_optimize_fixture fmt::fmt)
ss_add_test(test_optimize_joint_targets SOURCES joint_targets_test.cpp LIBS ss_optimize_fixture)
ss_add_test(test_optimize_posture SOURCES posture_optimisation_test.cpp LIBS ss_optimize_fixture)
