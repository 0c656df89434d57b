// A modular 6-DOF arm: read the module catalogue and the assembly (its AIM),
// generate the model, print the local POE parameters, and evaluate the tool
// pose three ways (the model, the POE product, D-H) and the dynamics two ways
// (rnea and the configuration-independent closed form); exits with status 2
// if they disagree. docs/modular.md.
//
//   modular_arm [catalogue.yaml assembly.yaml]
#include <cstdio>
#include <iostream>

#include "modyn/modular/closed_form_dynamics.hpp"
#include "modyn/modular/model_builder.hpp"
#include "modyn/modyn.hpp"

#ifndef MODYN_EXAMPLE_DIR
#define MODYN_EXAMPLE_DIR "."
#endif

int main(int argc, char** argv) {
  using namespace modyn;
  using namespace modyn::modular;
  const std::string dir = MODYN_EXAMPLE_DIR;
  const std::string cat_path = argc > 2 ? argv[1] : dir + "/models/modules_catalog.yaml";
  const std::string asm_path = argc > 2 ? argv[2] : dir + "/models/modular_6dof_assembly.yaml";
  try {
    const Catalogue cat = loadCatalogue(cat_path);
    const AssemblySpec spec = loadAssembly(asm_path);
    const KinematicGraph graph = buildKinematicGraph(cat, spec);  // checks the AIM
    auto robot = buildManipulator(planComponents(cat, spec, graph));
    const Model& m = robot->model();
    const PoeModel poe = poeFromAssembly(cat, spec, graph);
    std::printf("%s: %d dof, %.3f kg\n", m.name.c_str(), m.nv, m.totalMass());
    for (const PoeJoint& j : poe.joints)
      std::printf(
          "  %-4s T0 p = [% .3f % .3f % .3f]  s = [% .3f % .3f % .3f | % .3f % .3f % .3f]\n",
          j.name.c_str(), j.T0.p.x(), j.T0.p.y(), j.T0.p.z(), j.twist.v.x(), j.twist.v.y(),
          j.twist.v.z(), j.twist.w.x(), j.twist.w.y(), j.twist.w.z());

    VectorX q(m.nq), qd(m.nv), qdd(m.nv);
    q << 0.3, -0.8, 1.1, -0.4, 0.7, 0.2;
    qd << 0.5, -0.2, 0.3, 0.1, -0.6, 0.4;
    qdd << 1.0, 0.5, -0.5, 0.2, 0.3, -0.1;
    Data data(m);
    const std::string tool = spec.links.back().name;  // the end effector: its frame is the tool
    const Transform T_model = framePlacement(m, data, q, m.frameId(tool));
    PoeData pd(poe);
    poeForwardKinematics(poe, pd, q);
    const Transform tool_in_link = cat.findLink(spec.links.back().module)->tool;
    const Transform T_poe = pd.oMi.back() * tool_in_link;
    const DhChain dh = dhFromPoe(poe, tool_in_link);
    const Transform T_dh = dh.pose(q.data());
    std::cout << "tool position, model: " << T_model.p.transpose() << "\n"
              << "               POE:   " << T_poe.p.transpose() << "\n"
              << "               D-H:   " << T_dh.p.transpose() << "\n";

    const VectorX tau = rnea(m, data, q, qd, qdd);
    const ClosedFormDynamics cf = closedFormDynamics(poe, q, qd);
    const VectorX tau_cf = cf.M * qdd + cf.C * qd + cf.N + cf.friction;
    std::cout << "tau, rnea:        " << tau.transpose() << "\n"
              << "tau, closed form: " << tau_cf.transpose() << "\n"
              << "max difference:   " << (tau - tau_cf).cwiseAbs().maxCoeff() << "\n";
    // As a test (ctest example_modular_arm): the formulations must agree.
    if (!T_model.isApprox(T_poe, 1e-12) || !T_model.isApprox(T_dh, 1e-12) ||
        !((tau - tau_cf).cwiseAbs().maxCoeff() < 1e-10)) {
      std::fprintf(stderr, "modular_arm: the formulations disagree\n");
      return 2;
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "modular_arm: %s\n", e.what());
    return 1;
  }
  return 0;
}
