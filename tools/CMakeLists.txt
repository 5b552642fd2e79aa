# Project tools: the model bundler and the benchmarks.
add_executable(bundle_model bundle_model.cpp)
target_link_libraries(bundle_model PRIVATE ss_model)

# Regenerates models/gait2354.osim from the reference copy in ../shared.
add_custom_target(update-bundled-model
  COMMAND bundle_model ${STANCESWEEP_SHARED_DIR}/models/opensim-models/gait2354_simbody.osim
          ${PROJECT_SOURCE_DIR}/models/gait2354.osim
  DEPENDS bundle_model
  COMMENT "Regenerating models/gait2354.osim from the OpenSim reference model")
add_subdirectory(bench)
