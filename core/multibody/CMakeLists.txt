add_library(ss_multibody STATIC model_system.cpp simtk_function.cpp dynamics.cpp joint_transform.cpp body_snapshot.cpp spatial_transform_mobilizer.cpp force_elements.cpp)
target_link_libraries(ss_multibody PUBLIC ss_model stancesweep_simbody PRIVATE fmt::fmt)
