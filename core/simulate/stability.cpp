#include "core/simulate/stability.h"

#include <cmath>

namespace stancesweep::simulate {

double stability_index(double time_to_fall_s) {
  if (!(time_to_fall_s > 0.0)) return 0.0;
  if (time_to_fall_s >= kStableHorizon_s) return 1.0;
  return -std::expm1(-time_to_fall_s * time_to_fall_s);  // 1 - exp(-T^2) without cancellation for small T
}

}  // namespace stancesweep::simulate
