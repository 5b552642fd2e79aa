# Tests of the sweep's execution (runner/execute/), the dry physics and the
# run / optimize / resume / simulate commands.
add_library(ss_execute_test_fixture STATIC execute_fixture.cpp)
target_link_libraries(ss_execute_test_fixture PUBLIC ss_results ss_spec ss_test_support stancesweep_flags PRIVATE fmt::fmt)

ss_add_test(test_execute_study_definition SOURCES study_definition_test.cpp LIBS ss_execute ss_execute_test_fixture)
ss_add_test(test_execute_dry_physics SOURCES dry_physics_test.cpp LIBS ss_study_settings ss_execute_test_fixture)
ss_add_test(test_execute_result_writer SOURCES result_writer_test.cpp LIBS ss_execute ss_execute_test_fixture LABELS concurrency)
ss_add_test(test_execute_progress SOURCES progress_test.cpp LIBS ss_execute)
ss_add_test(test_execute_stored_study SOURCES stored_study_test.cpp LIBS ss_execute ss_execute_test_fixture)
ss_add_test(test_execute_executor SOURCES executor_test.cpp LIBS ss_execute ss_study_settings ss_execute_test_fixture LABELS concurrency)
ss_add_test(test_execute_determinism SOURCES executor_concurrency_test.cpp LIBS ss_execute ss_study_settings ss_execute_test_fixture
            LABELS concurrency)
# The real physics (core/study/stance_study.cpp) on the quick example's gait2354 model.
ss_add_test(test_execute_stance_physics SOURCES stance_physics_test.cpp
            LIBS ss_study_settings ss_optimize ss_simulate ss_model stancesweep_simbody)
# The method's outcome checks: equilibrium at t = -0.25, SRS stands at D = 0, side of the fall at +-0.5 m.
ss_add_test(test_execute_stance_outcomes SOURCES stance_outcomes_test.cpp
            LIBS ss_study_settings ss_optimize ss_simulate ss_model stancesweep_simbody)
ss_add_test(test_execute_run_cli SOURCES run_cli_test.cpp LIBS ss_execute_test_fixture nlohmann_json::nlohmann_json)
ss_add_test(test_execute_cli_determinism SOURCES cli_determinism_test.cpp LIBS ss_execute_test_fixture fmt::fmt LABELS concurrency)

# kill -9 at 20 random instants of a dry sweep of about 30 s, resuming in between
# (tools/kill_test.sh): the final tables equal an uninterrupted run's.
add_test(NAME test_execute_kill COMMAND ${PROJECT_SOURCE_DIR}/tools/kill_test.sh --dry-physics --threads 2 $<TARGET_FILE:stancesweep>
                                        ${CMAKE_CURRENT_SOURCE_DIR}/kill_test.toml)
set_tests_properties(test_execute_kill PROPERTIES LABELS slow TIMEOUT 900
                     ENVIRONMENT "STANCESWEEP_DRY_LEVEL_COST_US=400000;STANCESWEEP_DRY_TASK_COST_US=40000")
ss_add_test(test_execute_axes SOURCES axes_execute_test.cpp LIBS ss_execute ss_study_settings ss_execute_test_fixture fmt::fmt LABELS concurrency)
# [model] locked_coordinates, [coactivation] actuated_coordinates and reserves on the real physics.
ss_add_test(test_execute_balance SOURCES balance_test.cpp LIBS ss_study_settings ss_optimize ss_simulate ss_model stancesweep_simbody)
# Fall modes on the real physics, in cases whose mode is known (knees locked, all but the ankles locked).
ss_add_test(test_execute_fall_mode SOURCES fall_mode_physics_test.cpp LIBS ss_study_settings ss_optimize ss_simulate ss_model stancesweep_simbody)
ss_add_test(test_execute_refine_cli SOURCES refine_cli_test.cpp LIBS ss_execute_test_fixture ss_spec fmt::fmt LABELS concurrency)
# Short-range stiffness on the Hill muscle (hill-srs) on the quick example's base level (real physics).
ss_add_test(test_execute_hill_srs SOURCES hill_srs_physics_test.cpp
            LIBS ss_study_settings ss_optimize ss_simulate ss_model stancesweep_simbody)
# The stretch reflex on the quick example's Hill muscles (real physics).
ss_add_test(test_execute_feedback SOURCES feedback_physics_test.cpp
            LIBS ss_study_settings ss_optimize ss_simulate ss_model stancesweep_simbody LABELS concurrency)
# The muscle groups a store keeps: the real study's at its standing posture, the dry study's at the nominal one.
ss_add_test(test_execute_muscle_groups SOURCES muscle_groups_store_test.cpp LIBS ss_execute ss_study_settings ss_study ss_rig ss_model)
