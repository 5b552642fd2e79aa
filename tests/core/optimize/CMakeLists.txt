ss_add_test(test_optimize SOURCES standing_equilibrium_test.cpp LIBS ss_optimize)
ss_add_test(test_static_optimization SOURCES static_optimization_test.cpp LIBS ss_optimize fmt::fmt Threads::Threads
            LABELS concurrency)
