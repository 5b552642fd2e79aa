#include "runner/spec/sweep_spec.h"

namespace stancesweep::spec {

const char* to_string(MuscleModel m) { return m == MuscleModel::Hill ? "hill" : "srs"; }
const char* to_string(TendonMode t) { return t == TendonMode::Compliant ? "compliant" : "rigid"; }
const char* to_string(StiffnessEstimate s) { return s == StiffnessEstimate::Srs ? "srs" : "hill"; }

}  // namespace stancesweep::spec
