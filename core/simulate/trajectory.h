#pragma once
// What one perturbation simulation records at the output rate. Arrays are
// row-major with one row per sample; `samples` rows in all.
#include <cstddef>
#include <string>
#include <vector>

namespace stancesweep::simulate {

// Shapes shared by every task of a study (the store sizes its datasets from it).
struct TrajectoryLayout {
  std::vector<std::string> coordinate_names;  // q and u columns
  std::vector<std::string> muscle_names;      // muscle force columns (when recorded)
  int max_bos_vertices = 0;                   // BOS polygon rows are padded with NaN to this
  int max_samples = 0;                        // grid samples plus the final (fall) instant
  bool muscle_forces = false;
};

struct Trajectory {
  std::size_t samples = 0;
  std::vector<double> time_s;              // samples
  std::vector<double> q;                   // samples x coordinates (rad or m)
  std::vector<double> u;                   // samples x coordinates (rad/s or m/s)
  std::vector<double> com_m;               // samples x 3, ground frame
  std::vector<double> com_velocity_m_per_s;  // samples x 3
  std::vector<double> platform_m;          // samples: platform displacement along x
  std::vector<double> bos_m;               // samples x max_bos_vertices x 2 (x, z), NaN padded
  std::vector<int> bos_vertices;           // samples: vertices in use
  std::vector<double> contact_force_N;     // samples x 3: total force of the platform on the feet
  std::vector<double> cop_m;               // samples x 3: centre of pressure, ground frame
  std::vector<double> muscle_force_N;      // samples x muscles (empty unless layout.muscle_forces)
};

}  // namespace stancesweep::simulate
