#pragma once
// Writing an identification back into a robot's component description, so
// that the identified model can be saved as a model file (saveYaml): the
// bodies' inertias, the rods' masses and the joints' friction and rotor
// inertia.
#include "modyn/calibration/dynamic_identification.hpp"
#include "modyn/manipulator.hpp"

namespace modyn {

// Sets `robot`'s description (the model `result` was identified on) so that
// init() gives identifiedModel(robot.model(), result, layout): rod masses as
// identified; each body's change of inertia carried by the first Link or Body
// merged into it (the others kept); the gears' viscous and Coulomb friction
// and rotor inertia. Throws Error naming the body when a change has no Link
// or Body to carry it, or leaves that component without a positive mass.
void applyIdentification(Manipulator& robot, const DynamicIdentificationResult& result,
                         const IdentificationLayout& layout = {});

}  // namespace modyn
