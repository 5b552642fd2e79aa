# Every dependency is a Debian package (tools/setup installs them), found with
# find_package or pkg-config. Nothing is downloaded at build time.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Simbody CONFIG REQUIRED)
find_package(Eigen3 CONFIG REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(TBB CONFIG REQUIRED)
set(HDF5_PREFER_PARALLEL OFF)
find_package(HDF5 REQUIRED COMPONENTS C)
if(HDF5_IS_PARALLEL)
  message(FATAL_ERROR "StanceSweep needs the serial HDF5 build (libhdf5-dev), found a parallel one")
endif()
find_package(fmt CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(tinyxml2 CONFIG REQUIRED)
# OpenMPI (libopenmpi-dev) for run --mpi; required, so every build can run a study across nodes.
find_package(MPI REQUIRED COMPONENTS C)

add_library(stancesweep_hdf5 INTERFACE)
target_include_directories(stancesweep_hdf5 SYSTEM INTERFACE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_link_libraries(stancesweep_hdf5 INTERFACE ${HDF5_C_LIBRARIES})
target_compile_definitions(stancesweep_hdf5 INTERFACE ${HDF5_C_DEFINITIONS} H5_USE_110_API)

add_library(stancesweep_simbody INTERFACE)
target_link_libraries(stancesweep_simbody INTERFACE SimTKsimbody SimTKmath SimTKcommon)
