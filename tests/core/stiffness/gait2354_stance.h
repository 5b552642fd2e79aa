#pragma once
// gait2354 assembled once per test process, at the method.md 2.2 stance posture
// (core/rig/posture.h), with its muscle paths: shared read-only by the stiffness tests.
#include <memory>
#include <vector>

#include "core/model/osim_reader.h"
#include "core/multibody/model_system.h"
#include "core/path/geometry_path.h"
#include "core/rig/posture.h"
#include "tests/support/test_paths.h"

namespace stancesweep::test {

struct Gait2354Stance {
  std::unique_ptr<multibody::ModelSystem> system;
  std::vector<path::MusclePath> paths;
  SimTK::State state;  // stance posture, zero speeds, realized to Position

  int coordinate(const std::string& name) const { return system->model().find_coordinate(name).value(); }
  int path_of(const std::string& muscle) const { return system->model().find_muscle(muscle).value(); }
  std::vector<double> activations(double a) const { return std::vector<double>(paths.size(), a); }
  // A copy of the stance state with one coordinate moved.
  SimTK::State with(const std::string& coordinate_name, double value) const {
    SimTK::State s = state;
    system->set_q(s, coordinate(coordinate_name), value);
    system->system().realize(s, SimTK::Stage::Position);
    return s;
  }
};

inline const Gait2354Stance& gait2354_stance() {
  static const Gait2354Stance stance = [] {
    Gait2354Stance g;
    g.system = std::make_unique<multibody::ModelSystem>(model::read_osim_file(reference_model("gait2354_simbody.osim")));
    g.system->realize_topology();
    g.paths = path::compile_paths(*g.system);
    g.state = g.system->default_state();
    const std::vector<double> q = rig::initial_posture(g.system->model(), "stance", {});
    for (std::size_t c = 0; c < q.size(); ++c) g.system->set_q(g.state, int(c), q[c]);
    g.system->system().realize(g.state, SimTK::Stage::Position);
    return g;
  }();
  return stance;
}

}  // namespace stancesweep::test
