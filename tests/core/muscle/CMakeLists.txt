# Tests of core/muscle: the Thelen 2003 model, the SRS spring and short-range stiffness on the Hill muscle (all fast).
ss_add_test(test_muscle
  SOURCES bracketed_newton_test.cpp thelen2003_curves_test.cpp thelen2003_state_test.cpp
          thelen2003_equilibrium_test.cpp thelen2003_reference_test.cpp srs_test.cpp hill_srs_test.cpp
  LIBS ss_muscle)
