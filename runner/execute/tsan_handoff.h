#pragma once
// Debian's oneTBB is not built with ThreadSanitizer, so the ordering its
// scheduler guarantees (what a thread did before putting a message happens
// before the body that receives it) is invisible to TSan, which would report a
// race at every hand-over. The executor states that ordering with these, one
// sync object per hand-over; without TSan they do nothing. TSan builds also get
// a default suppression for races whose racing access lies in TBB's own headers
// (its task objects are recycled through a pool inside the uninstrumented
// library): those are about TBB, not about StanceSweep.
namespace stancesweep::execute {

// Everything this thread did so far comes before a later taken_over(sync).
void handed_over(const void* sync);
void taken_over(const void* sync);

}  // namespace stancesweep::execute
