add_library(ss_model STATIC model.cpp model_checks.cpp osim_reader.cpp osim_writer.cpp functions.cpp)
target_link_libraries(ss_model PUBLIC ss_common PRIVATE tinyxml2::tinyxml2 Eigen3::Eigen fmt::fmt)
