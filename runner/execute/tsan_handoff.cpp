#include "runner/execute/tsan_handoff.h"

#if defined(__SANITIZE_THREAD__)
extern "C" {
void __tsan_acquire(void* address);
void __tsan_release(void* address);
// By function (tbb::detail::...) and by file: an access inlined from TBB's
// headers can be symbolised as a bare operator() or finalize at a line of them.
// Open MPI's TCP transport takes its own locks in both orders while it connects
// the ranks (mca_btl_tcp_add_procs, inside MPI_Init): a lock-order inversion
// within that third-party library, which StanceSweep's code cannot affect.
const char* __tsan_default_suppressions() {
  return "race_top:tbb::detail::\n"
         "race_top:/oneapi/tbb/\n"
         "deadlock:mca_btl_tcp_add_procs\n";
}
}
#endif

namespace stancesweep::execute {

#if defined(__SANITIZE_THREAD__)
void handed_over(const void* sync) { __tsan_release(const_cast<void*>(sync)); }
void taken_over(const void* sync) { __tsan_acquire(const_cast<void*>(sync)); }
#else
void handed_over(const void*) {}
void taken_over(const void*) {}
#endif

}  // namespace stancesweep::execute
