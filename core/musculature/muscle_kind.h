#pragma once
// Which force law the muscle force element evaluates (muscle_forces.h), apart so
// that the muscle-model registry (core/study/muscle_models.h) names it without Simbody.
namespace stancesweep::musculature {

// HillSrs: the Hill muscle with short-range stiffness over the first stretch
// (core/muscle/hill_srs.h); everything the Hill muscle has, it has too.
enum class MuscleKind { Hill, Srs, HillSrs };

}  // namespace stancesweep::musculature
