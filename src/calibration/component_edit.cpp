// Writing component parameter offsets into a Manipulator's description.
#include "modyn/calibration/component_edit.hpp"

#include <cmath>

#include "modyn/errors.hpp"
#include "modyn/math/lie.hpp"

namespace modyn {

ComponentParameterEditor::ComponentParameterEditor(Manipulator& robot) : robot_(robot) {
  if (!robot_.initialized()) robot_.init();
  // A rod given as 0 is measured at the assembly by init(); hold it there.
  for (const LoopClosure& l : robot_.model().loops)
    if (auto* rod = dynamic_cast<ConnectingRod*>(robot_.find(l.rod)))
      if (rod->length() != l.length) rod->setLength(l.length);
  robot_.init();
  const Model& m = robot_.model();
  names_ = m.component_parameter_names;
  for (const ComponentParameter& p : m.component_parameters) {
    Nominal n;
    n.param = p;
    n.component = robot_.find(p.component);
    switch (p.kind) {
      case ComponentParameterKind::Placement:
        if (n.component == nullptr) {  // a Link's port, "link.port"
          const size_t dot = p.component.rfind('.');
          n.port_link = dot == std::string::npos
                            ? nullptr
                            : dynamic_cast<Link*>(robot_.find(p.component.substr(0, dot)));
          if (n.port_link == nullptr)
            throw ArgumentError("ComponentParameterEditor: no component or link port '" +
                                p.component + "' in robot '" + robot_.name() + "'");
          n.port = p.component.substr(dot + 1);
          for (const auto& pt : n.port_link->ports())
            if (pt.connector->name() == n.port) n.T0 = pt.placement;
        } else if (auto* b = dynamic_cast<Base*>(n.component)) {
          n.T0 = b->placement();
        } else if (auto* l = dynamic_cast<Link*>(n.component)) {
          n.T0 = l->placement();
        } else if (auto* f = dynamic_cast<FixedJoint*>(n.component)) {
          n.T0 = f->placement();
        } else {
          throw ArgumentError("ComponentParameterEditor: '" + p.component +
                              "' has a placement parameter but is not a base, link or fixed joint");
        }
        break;
      case ComponentParameterKind::Axis: {
        if (auto* j = dynamic_cast<Joint*>(n.component)) {
          n.a0 = j->axis().normalized();
          break;
        }
        // A universal joint's axis k, "<name>.k".
        const size_t dot = p.component.rfind('.');
        n.universal = dot == std::string::npos
                          ? nullptr
                          : dynamic_cast<UniversalJoint*>(robot_.find(p.component.substr(0, dot)));
        if (n.universal == nullptr)
          throw ArgumentError("ComponentParameterEditor: '" + p.component + "' is not a joint");
        n.axis_k = p.component.back() == '2' ? 2 : 1;
        n.a0 = n.universal->axis(n.axis_k).normalized();
        break;
      }
      case ComponentParameterKind::Length: {
        auto* r = dynamic_cast<ConnectingRod*>(n.component);
        if (r == nullptr)
          throw ArgumentError("ComponentParameterEditor: '" + p.component +
                              "' is not a connecting rod");
        n.L0 = r->length();
        break;
      }
      case ComponentParameterKind::Offset:
        if (auto* j = dynamic_cast<Joint*>(n.component))
          n.o0 = j->offset();
        else if (auto* r = dynamic_cast<ActuatedRod*>(n.component))
          n.o0 = r->offset();
        else
          throw ArgumentError("ComponentParameterEditor: '" + p.component +
                              "' has an offset but is not a joint or an actuated rod");
        break;
    }
    nominal_.push_back(std::move(n));
  }
}

void ComponentParameterEditor::apply(const VectorX& x) {
  if (x.size() != size())
    throw ArgumentError("ComponentParameterEditor::apply: " + std::to_string(x.size()) +
                        " values for the " + std::to_string(size()) +
                        " component parameters of robot '" + robot_.name() + "'");
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (!std::isfinite(x(i)))
      throw ArgumentError("ComponentParameterEditor::apply: " + names_[static_cast<size_t>(i)] +
                          " is not finite");
  for (const Nominal& n : nominal_) {
    const ComponentParameter& p = n.param;
    switch (p.kind) {
      case ComponentParameterKind::Placement: {
        const Transform T(n.T0.R * expSO3(x.segment<3>(p.col + 3)), n.T0.p + x.segment<3>(p.col));
        if (n.port_link != nullptr)
          n.port_link->setPortPlacement(n.port, T);
        else if (auto* b = dynamic_cast<Base*>(n.component))
          b->setPlacement(T);
        else if (auto* l = dynamic_cast<Link*>(n.component))
          l->setPlacement(T);
        else
          static_cast<FixedJoint*>(n.component)->setPlacement(T);
        break;
      }
      case ComponentParameterKind::Axis: {
        const Vector3 a = (n.a0 + x(p.col) * p.u1 + x(p.col + 1) * p.u2).normalized();
        if (n.universal != nullptr)
          n.universal->setAxis(n.axis_k, a);
        else
          static_cast<Joint*>(n.component)->setAxis(a);
        break;
      }
      case ComponentParameterKind::Length:
        static_cast<ConnectingRod*>(n.component)->setLength(n.L0 + x(p.col));
        break;
      case ComponentParameterKind::Offset:
        if (auto* j = dynamic_cast<Joint*>(n.component))
          j->setOffset(n.o0 + x(p.col));
        else
          static_cast<ActuatedRod*>(n.component)->setOffset(n.o0 + x(p.col));
        break;
    }
  }
  robot_.init();
}

void ComponentParameterEditor::chainToOffsets(const VectorX& x, Matrix6X& J) const {
  const Model& m = robot_.model();
  for (size_t k = 0; k < nominal_.size(); ++k) {
    const ComponentParameter& p = nominal_[k].param;
    const ComponentParameter& now = m.component_parameters[k];
    if (p.kind == ComponentParameterKind::Placement) {
      // R0 exp(x + dx) = R0 exp(x) exp(Jr(x) dx), Jr(x) = Jl(-x).
      const Vector3 r = x.segment<3>(p.col + 3);
      J.middleCols<3>(p.col + 3) = (J.middleCols<3>(p.col + 3) * leftJacobianSO3(-r)).eval();
    } else if (p.kind == ComponentParameterKind::Axis) {
      // a = w / |w|, w = a0 + x1 u1 + x2 u2: da/dx_i = (I - a a^T) u_i / |w|, and
      // the model's local directions u1', u2' span the plane normal to a.
      const Vector3 w = nominal_[k].a0 + x(p.col) * p.u1 + x(p.col + 1) * p.u2;
      Eigen::Matrix2d M;
      const Vector3* u[2] = {&p.u1, &p.u2};
      const Vector3* un[2] = {&now.u1, &now.u2};
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) M(j, i) = un[j]->dot(*u[i]) / w.norm();
      J.middleCols<2>(p.col) = (J.middleCols<2>(p.col) * M).eval();
    }
  }
}

}  // namespace modyn
