# Tests of core/stiffness: curve curvatures, the quasi-static muscle's activation
# derivatives, gait2354 joint stiffness, method.md 4's verification models.
ss_add_test(test_stiffness
  SOURCES curve_curvature_test.cpp quasi_static_muscle_test.cpp joint_stiffness_test.cpp
          verification_models_test.cpp
  LIBS ss_stiffness ss_rig)
# Many threads on one shared system, bit-for-bit against serial (tsan preset).
ss_add_test(test_stiffness_concurrency SOURCES concurrency_test.cpp LIBS ss_stiffness ss_rig LABELS concurrency)
