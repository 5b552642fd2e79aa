# One perturbation simulation: the stance model, the fall detector, metrics.
add_library(ss_simulate STATIC base_of_support.cpp stance_model.cpp fall_mode.cpp perturbation.cpp)
target_link_libraries(ss_simulate PUBLIC ss_rig ss_musculature PRIVATE fmt::fmt)
