# Delayed sensorimotor feedback: exact delays held in the State and the
# closed-form stability region of delayed PD feedback that verifies them.
add_library(ss_control STATIC delay.cpp delay_stability.cpp feedback.cpp)
target_link_libraries(ss_control PUBLIC stancesweep_simbody stancesweep_flags PRIVATE fmt::fmt)
