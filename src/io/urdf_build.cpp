// URDF import, the build half: the checked description (urdf_parse.cpp) becomes
// a Manipulator — a Link per <link>, a FixedJoint for each joint <origin> and the
// joint itself — and init() runs; its ModelErrors are placed at the line of the
// link or joint they are about.
#include "modyn/errors.hpp"
#include "modyn/io/urdf.hpp"
#include "text_file.hpp"
#include "urdf_description.hpp"

namespace modyn {

namespace {

using namespace urdf;

class UrdfBuilder {
 public:
  explicit UrdfBuilder(const UrdfDescription& d) : d_(d) {}

  std::unique_ptr<Manipulator> build(const UrdfOptions& options) {
    auto robot = std::make_unique<Manipulator>(d_.robot_name.empty() ? "robot" : d_.robot_name);
    Base& base = robot->add<Base>(uniqueName("world"));
    connect(*robot, base);
    std::vector<Link*> link_of(d_.links.size(), nullptr);
    for (size_t i = 0; i < d_.links.size(); ++i)
      link_of[i] = &robot->add<Link>(Transform::Identity(), d_.links[i].mass, d_.links[i].name);

    Link& root = *link_of[d_.root];
    if (options.floating_base) {
      auto& ff = robot->add<FreeFlyerJoint>(uniqueName("root_joint"));
      connect(base.frame_b, ff.frame_a);
      connect(ff.frame_b, root.frame_a);
    } else {
      connect(base.frame_b, root.frame_a);
    }
    // Children are connected in the byte order of their joint names; that
    // connection order is compile()'s depth-first order.
    for (size_t li = 0; li < d_.links.size(); ++li) {
      for (int ji : d_.children[li]) {
        const UrdfJoint& j = d_.joints[ji];
        Link& child = *link_of[d_.link_index.at(j.child)];
        Link& parent = *link_of[li];
        if (j.type == UrdfJointType::Fixed) {
          auto& f = robot->add<FixedJoint>(j.origin, j.name);
          connect(parent.frame_b, f.frame_a);
          connect(f.frame_b, child.frame_a);
          continue;
        }
        auto& offset = robot->add<FixedJoint>(j.origin);
        connect(parent.frame_b, offset.frame_a);
        Connector* out = nullptr;
        switch (j.type) {
          case UrdfJointType::Revolute:
          case UrdfJointType::Continuous: {
            auto& r = robot->add<RevoluteJoint>(j.axis, DRIVEN, j.name);
            r.setLimits(j.limits).setGear(j.gear).setSpring(j.spring);
            connect(offset.frame_b, r.frame_a);
            out = &r.frame_b;
            break;
          }
          case UrdfJointType::Prismatic: {
            auto& p = robot->add<PrismaticJoint>(j.axis, DRIVEN, j.name);
            p.setLimits(j.limits).setGear(j.gear).setSpring(j.spring);
            connect(offset.frame_b, p.frame_a);
            out = &p.frame_b;
            break;
          }
          case UrdfJointType::Floating: {
            auto& ff = robot->add<FreeFlyerJoint>(j.name);
            connect(offset.frame_b, ff.frame_a);
            out = &ff.frame_b;
            break;
          }
          case UrdfJointType::Fixed:
            break;
        }
        connect(*out, child.frame_a);
      }
    }
    robot->options().inertia = options.strict_inertia ? InertiaCheck::Reject : InertiaCheck::Warn;
    robot->options().couple_mimics = options.couple_mimics;
    robot->options().source_warnings = d_.warnings;
    for (const UrdfJoint& j : d_.joints)
      if (j.has_mimic)
        robot->options().mimics.push_back(
            {j.name, j.mimic.joint, j.mimic.multiplier, j.mimic.offset});
    try {
      robot->init();
    } catch (const ModelError& e) {
      throw ModelError(e, d_.source, d_.lineOf(e.component()));
    }
    return robot;
  }

 private:
  // "world" unless a link or joint already has that name.
  std::string uniqueName(const std::string& wanted) const {
    std::string n = wanted;
    if (wanted == "world" && (d_.link_index.contains(n) || d_.joint_index.contains(n)))
      n = "__world__";
    while (d_.link_index.contains(n) || d_.joint_index.contains(n)) n += "_";
    return n;
  }

  const UrdfDescription& d_;
};

}  // namespace

std::unique_ptr<Manipulator> loadUrdfString(const std::string& xml, const UrdfOptions& options,
                                            const std::string& source_name) {
  return UrdfBuilder(parseUrdf(xml, source_name)).build(options);
}

std::unique_ptr<Manipulator> loadUrdf(const std::string& path, const UrdfOptions& options) {
  return loadUrdfString(io::readTextFile(path), options, path);
}

}  // namespace modyn
