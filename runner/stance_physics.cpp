// Placeholder until the real physics (core/ behind runner/physics.h) is built
// in; the lead replaces this file. `--dry-physics` runs the runner without it.
#include <stdexcept>

#include "runner/physics.h"

namespace stancesweep::runner {

std::unique_ptr<Physics> make_stance_physics(const spec::SweepSpec&, const plan::Plan&) {
  throw std::runtime_error("the stance physics (static optimisation and simulation) is not built in yet");
}

}  // namespace stancesweep::runner
