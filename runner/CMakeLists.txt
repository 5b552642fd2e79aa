# Specification -> plan -> execution on TBB, and the command line that drives it.
add_library(ss_cli STATIC cli/version.cpp cli/logging.cpp cli/model_info.cpp)
target_link_libraries(ss_cli PUBLIC ss_model stancesweep_flags CLI11::CLI11 spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json
                      PRIVATE stancesweep_simbody PkgConfig::IPOPT TBB::tbb stancesweep_hdf5)

add_executable(stancesweep cli/main.cpp)
target_link_libraries(stancesweep PRIVATE ss_cli)
# The interface promises build/stancesweep.
set_target_properties(stancesweep PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_definitions(ss_cli PRIVATE STANCESWEEP_VERSION="${PROJECT_VERSION}")
