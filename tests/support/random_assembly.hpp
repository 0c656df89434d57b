#pragma once
// Random modular robots for the tests: a random catalogue (random port
// placements, axes, masses and drives) and a random tree AIM over it.
#include <random>

#include "modyn/modular/assembly_file.hpp"
#include "modyn/modular/catalogue.hpp"

namespace modyn::test {

struct RandomAssembly {
  modular::Catalogue catalogue;
  modular::AssemblySpec spec;
};

// `njoints` joint modules; each new link module hangs from a free port of an
// earlier one (the base has two ports, link modules 2 to 5). Joint modules
// J0, J1 are revolute, J2 prismatic, with random gears; about a quarter of
// the joint modules are mounted reversed (output on the parent link).
RandomAssembly randomAssembly(std::mt19937_64& rng, int njoints);

}  // namespace modyn::test
