#pragma once
// What one perturbation simulation measures (method.md 6), declared once: the
// store's tasks columns, the JSON of `simulate` and the layout document come
// from task_metric_descriptors(). A new per-task metric is a field here, a row
// there, its computation in simulate_perturbation (perturbation.cpp) and a test.
#include <array>
#include <limits>
#include <span>

#include "core/common/metric_descriptor.h"

namespace stancesweep::simulate {

struct TaskMetrics {
  double time_to_fall_s = std::numeric_limits<double>::quiet_NaN();  // from t = 0; <= 0 during the perturbation; t_end standing
  double stability_index = std::numeric_limits<double>::quiet_NaN();
  bool fell = false;  // false: still standing at t_end
  // Peak horizontal distance of the COM's projection from the BOS centroid, up to the fall or t_end.
  double com_excursion_max_m = std::numeric_limits<double>::quiet_NaN();
};

using TaskMetricDescriptor = metrics::Descriptor<TaskMetrics>;

inline std::span<const TaskMetricDescriptor> task_metric_descriptors() {
  static const std::array<TaskMetricDescriptor, 4> table{{
      {"time_to_fall", "s", "time from t = 0 to the COM leaving the BOS; <= 0 if during the perturbation; t_end when standing (method.md 6)",
       &TaskMetrics::time_to_fall_s},
      {"stability_index", "", "S = 0 if T <= 0, 1 - exp(-T^2) if 0 < T < 2, 1 if T >= 2 (T = time_to_fall in s)",
       &TaskMetrics::stability_index},
      {"fell", "", "1 when the COM left the BOS, 0 when still standing at t_end", &TaskMetrics::fell},
      {"com_excursion_max_m", "m",
       "peak horizontal distance of the COM's projection from the BOS centroid, from the start to the fall or t_end",
       &TaskMetrics::com_excursion_max_m, true},
  }};
  return table;
}

}  // namespace stancesweep::simulate
