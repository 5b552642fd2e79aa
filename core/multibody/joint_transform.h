#pragma once
// A joint's mobilizer transform X_FM (child's M frame in the parent's F frame)
// as a function of its coordinates, computed from the model description alone:
// rotations about the three rotation axes in sequence, each about the axis as
// rotated by the previous ones (body-fixed), then the translation along the
// three translation axes of F -- the convention of Simbody's function-based
// mobilizer that OpenSim's CustomJoint uses.
#include <vector>

#include "core/common/simbody.h"
#include "core/model/model.h"

namespace stancesweep::multibody {

// A PhysicalOffsetFrame's transform: body-fixed X-Y-Z rotation, then translation.
SimTK::Transform offset_transform(const model::Vec3& translation, const model::Vec3& xyz_body_fixed);

// Transform of a frame in the body it is fixed to (X_BF).
SimTK::Transform frame_in_body(const model::Model& model, int frame);

// `q` holds the joint's coordinate values in the joint's own order.
SimTK::Transform mobilizer_transform(const model::Joint& joint, const std::vector<double>& q);

// Every body's pose in ground (X_GB, by model body index) with the model's
// coordinates at `q` (model coordinate order), composed joint by joint.
std::vector<SimTK::Transform> body_poses(const model::Model& model, const std::vector<double>& q);

}  // namespace stancesweep::multibody
