#include "support/random_assembly.hpp"

#include <cmath>

#include "support/test_models.hpp"

namespace modyn::test {

namespace {
// prefix + k, appended (GCC 12 warns falsely about "L" + std::to_string(k)).
std::string named(const char* prefix, int k) {
  return std::string(prefix).append(std::to_string(k));
}
// An instance of `module` named `name` (the other members default).
modular::ModuleInstance moduleInstance(std::string name, std::string module) {
  modular::ModuleInstance m;
  m.name = std::move(name);
  m.module = std::move(module);
  return m;
}

}  // namespace

RandomAssembly randomAssembly(std::mt19937_64& rng, int njoints) {
  using namespace modular;
  RandomAssembly r;
  std::uniform_int_distribution<int> nports(2, 5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  LinkModule base;
  base.name = "BASE";
  base.kind = LinkModuleKind::Base;
  base.ports = {randomTransform(rng), randomTransform(rng)};
  r.catalogue.name = "random";
  r.catalogue.links.push_back(base);
  for (int k = 0; k < 3; ++k) {
    LinkModule l;
    l.name = named("L", k);
    l.mass = randomMassProperties(rng);
    for (int p = nports(rng); p > 0; --p) l.ports.push_back(randomTransform(rng));
    r.catalogue.links.push_back(l);
    JointModule j;
    j.name = named("J", k);
    j.kind = k == 2 ? JointKind::Prismatic : JointKind::Revolute;
    j.axis = randomTransform(rng).R.col(0);
    j.input = randomTransform(rng);
    j.output = randomTransform(rng);
    j.housing = randomMassProperties(rng);
    j.rotor = randomMassProperties(rng);
    j.gear = Gear{1.0 + 50.0 * u(rng), 1e-4 * u(rng), 0.3 * u(rng), 0.2 * u(rng)};
    r.catalogue.joints.push_back(j);
  }
  r.spec.base = std::string(1, 'b');  // not = "b": GCC 12 -O3 warns falsely (-Wstringop-overflow)
  r.spec.links.push_back(moduleInstance("b", "BASE"));
  std::vector<std::vector<bool>> used{std::vector<bool>(base.ports.size(), false)};
  struct Edge {
    int parent_row, parent_port, child_port;
  };
  std::vector<Edge> edges;
  for (int c = 0; c < njoints; ++c) {
    std::vector<std::pair<int, int>> free;
    for (size_t row = 0; row < used.size(); ++row)
      for (size_t p = 0; p < used[row].size(); ++p)
        if (!used[row][p]) free.emplace_back(static_cast<int>(row), static_cast<int>(p));
    const auto [row, port] = free[std::uniform_int_distribution<size_t>(0, free.size() - 1)(rng)];
    used[static_cast<size_t>(row)][static_cast<size_t>(port)] = true;
    const int module = std::uniform_int_distribution<int>(1, 3)(rng);
    const LinkModule& lm = r.catalogue.links[static_cast<size_t>(module)];
    const int in =
        std::uniform_int_distribution<int>(0, static_cast<int>(lm.ports.size()) - 1)(rng);
    std::vector<bool> mine(lm.ports.size(), false);
    mine[static_cast<size_t>(in)] = true;
    used.push_back(mine);
    r.spec.links.push_back(moduleInstance(named("l", c), lm.name));
    r.spec.joints.push_back(
        moduleInstance(named("j", c), named("J", std::uniform_int_distribution<int>(0, 2)(rng))));
    edges.push_back({row, port + 1, in + 1});
  }
  r.spec.aim.setZero(r.spec.rows(), r.spec.cols());
  r.spec.aim_turn.setZero(r.spec.rows(), r.spec.cols());
  // A third of the attachments turned about their port axis: quarter turns or any angle.
  const auto turn = [&]() {
    const double t = u(rng);
    if (t > 1.0 / 3.0) return 0.0;
    return t < 1.0 / 6.0 ? (1.0 + std::floor(3.0 * u(rng))) * (M_PI / 2.0)
                         : 2.0 * M_PI * (u(rng) - 0.5);
  };
  for (int c = 0; c < r.spec.cols(); ++c) {
    const Edge& e = edges[static_cast<size_t>(c)];
    // A quarter of the joints mounted the other way round (their output on the
    // parent: a negative entry); some normal ones say so explicitly (-child port).
    const double mount = u(rng);
    r.spec.aim(e.parent_row, c) = mount < 0.25 ? -e.parent_port : e.parent_port;
    r.spec.aim(c + 1, c) = mount > 0.85 ? -e.child_port : e.child_port;
    r.spec.aim_turn(e.parent_row, c) = turn();
    r.spec.aim_turn(c + 1, c) = turn();
  }
  return r;
}

}  // namespace modyn::test
