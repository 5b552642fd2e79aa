#pragma once
// Small JSON inputs of the model commands: a pose (coordinate name -> value in
// rad or m) and a set of activations (muscle name -> value, or {"*": a}),
// each given as a file or inline (an argument starting with '{' is the JSON).
#include <map>
#include <string>

#include "core/model/model.h"

namespace stancesweep::cli {

// Coordinate index -> value. Unknown names, non-numbers and values outside a
// clamped coordinate's range are InputErrors naming the file (or --pose) and key.
std::map<int, double> read_pose_file(const std::string& argument, const model::Model& model);

// One activation per muscle (model order). "*" sets every muscle not named
// explicitly; muscles left unset take `fallback`. Values must lie in [0, 1].
std::vector<double> read_activations_file(const std::string& argument, const model::Model& model, double fallback);

}  // namespace stancesweep::cli
