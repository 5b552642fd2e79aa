#pragma once
// The muscle models a study can simulate: one table, so that a new model is one
// entry here (and its force law in core/muscle and core/musculature). The
// specification, ids, the stance study and the report read names and behaviour
// from it; nothing maps an unknown model onto a known one.
#include <array>
#include <compare>
#include <cstdint>

#include "core/musculature/muscle_kind.h"

namespace stancesweep::study {

// How a task's muscles start from its level's activation set (method.md 5: every
// muscle model starts with the same activations and the same forces).
enum class InitialForces {
  // Fibre-tendon equilibrium at the posture (rigid tendon: nothing to set);
  // with short-range stiffness, its springs from that Hill state.
  FibreEquilibrium,
  SpringsAtHillForce,  // springs carrying the Hill force of the optimiser's tendon mode
};

struct MuscleModelEntry {
  const char* name;         // in [muscles] models, configuration ids and the store
  const char* description;  // for messages and docs
  musculature::MuscleKind kind;  // how the stance model's muscles are built
  InitialForces initial_forces;
};

inline constexpr std::array kMuscleModelTable{
    MuscleModelEntry{"hill", "Hill-type (Thelen 2003) muscle-tendon units", musculature::MuscleKind::Hill,
                     InitialForces::FibreEquilibrium},
    MuscleModelEntry{"srs", "short-range-stiffness springs", musculature::MuscleKind::Srs, InitialForces::SpringsAtHillForce},
    MuscleModelEntry{"hill-srs", "Hill-type muscle-tendon units with short-range stiffness over the first stretch",
                     musculature::MuscleKind::HillSrs, InitialForces::FibreEquilibrium},
};

// A muscle model: its row of kMuscleModelTable. Ordered as the table lists them.
struct MuscleModel {
  std::uint8_t index = 0;

  static const MuscleModel Hill;
  static const MuscleModel Srs;
  static const MuscleModel HillSrs;

  const MuscleModelEntry& entry() const { return kMuscleModelTable[index]; }
  auto operator<=>(const MuscleModel&) const = default;
};
inline constexpr MuscleModel MuscleModel::Hill{0};
inline constexpr MuscleModel MuscleModel::Srs{1};
inline constexpr MuscleModel MuscleModel::HillSrs{2};

// Every muscle model, in table order (the order messages and docs list them).
inline constexpr auto kMuscleModels = [] {
  std::array<MuscleModel, kMuscleModelTable.size()> all{};
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = MuscleModel{static_cast<std::uint8_t>(i)};
  return all;
}();

inline const char* to_string(MuscleModel m) { return m.entry().name; }

}  // namespace stancesweep::study
