#include "runner/cli/version.h"

#include <IpoptConfig.h>
#include "core/common/simbody.h"
#include <fmt/format.h>
#include <hdf5.h>
#include <oneapi/tbb/version.h>

namespace stancesweep::cli {

std::string stancesweep_version() { return STANCESWEEP_VERSION; }

std::string version_report() {
  int sb_major = 0, sb_minor = 0, sb_build = 0;
  SimTK_version_simbody(&sb_major, &sb_minor, &sb_build);
  unsigned h5_major = 0, h5_minor = 0, h5_release = 0;
  H5get_libversion(&h5_major, &h5_minor, &h5_release);
  hbool_t threadsafe = 0;
  H5is_library_threadsafe(&threadsafe);
  return fmt::format(
      "stancesweep {}\n"
      "  Simbody {}.{}.{}\n"
      "  Ipopt   {}\n"
      "  oneTBB  {} (runtime {})\n"
      "  HDF5    {}.{}.{} ({}thread-safe)\n",
      STANCESWEEP_VERSION, sb_major, sb_minor, sb_build, IPOPT_VERSION, TBB_VERSION_STRING, TBB_runtime_version(),
      h5_major, h5_minor, h5_release, threadsafe ? "" : "not ");
}

}  // namespace stancesweep::cli
