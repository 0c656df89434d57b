#pragma once
// Sensitivity of a frame's pose to the physical kinematic parameters of the
// model, for calibration. A pose change is written as the world-aligned twist
// [dp; dtheta] of the frame (as for frame Jacobians). Parameters of the joint
// into body i (i >= 1):
//   Translation: model.placement[i].p += d           (parent-body axes)
//   Rotation:    model.placement[i].R  = R exp([d])  (joint-frame axes)
//   Axis:        model.axis[i]        += d           (joint-frame axes, not re-normalised;
//                only the two directions orthogonal to the axis keep it a unit vector)
#include "modyn/algorithms/kinematics.hpp"

namespace modyn {

enum class KinematicParameter { Translation, Rotation, Axis };

// 6 x 3 sensitivity of `frame` to the parameters `kind` of body `body`, from the
// poses in data.oMi (run forwardKinematics(q) first). Zero when the body does
// not support the frame, and for the axis of a free-flyer or spherical joint.
Eigen::Matrix<double, 6, 3> frameParameterJacobian(const Model& model, const Data& data,
                                                   ConstVectorRef q, int frame, int body,
                                                   KinematicParameter kind);

// All of them: 6 x 9*(nbodies-1), columns [translation(3) rotation(3) axis(3)]
// for body 1, then body 2, ... Fills data.Jparam; runs forwardKinematics(q).
const Matrix6X& frameKinematicParameterJacobian(const Model& model, Data& data, ConstVectorRef q,
                                                int frame);

// Per component as written in the description (see ComponentParameter in
// model.hpp): 6 x Model::component_parameter_names.size(), a link's, port's,
// fixed joint's or the base's placement (x y z rx ry rz), a joint's axis
// (axis1 axis2), a connecting rod's length; model.componentParameterId("l1.rz")
// gives a column, model.component_parameters[model.componentId("l1")].col the
// first of a component's. Through loops as above. Fills data.Jcomp; runs
// forwardKinematics(q).
const Matrix6X& frameComponentParameterJacobian(const Model& model, Data& data, ConstVectorRef q,
                                                int frame);

}  // namespace modyn
