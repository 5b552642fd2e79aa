# The model's muscles as a Simbody force element (Hill-type Thelen 2003 or SRS springs).
add_library(ss_musculature STATIC muscle_forces.cpp)
target_link_libraries(ss_musculature PUBLIC ss_path ss_muscle ss_multibody ss_control)
