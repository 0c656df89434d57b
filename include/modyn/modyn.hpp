#pragma once
// Everything of modyn in one include.
#include "modyn/algorithms/configuration.hpp"
#include "modyn/algorithms/jacobian.hpp"
#include "modyn/algorithms/kinematics.hpp"
#include "modyn/compile/compile.hpp"
#include "modyn/errors.hpp"
#include "modyn/math/inertia.hpp"
#include "modyn/math/lie.hpp"
#include "modyn/math/spatial.hpp"
#include "modyn/model/assembly.hpp"
#include "modyn/model/bodies.hpp"
#include "modyn/model/joints.hpp"
#include "modyn/model/manipulator.hpp"
