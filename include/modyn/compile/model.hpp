#pragma once
// The compiled, flat model: arrays indexed by body (body 0 is the world), laid
// out for the algorithms. Built by compile(); immutable afterwards.
#include <cstdint>
#include <string>
#include <vector>

#include "modyn/joint/joint_type.hpp"
#include "modyn/math/inertia.hpp"
#include "modyn/model/joints.hpp"

namespace modyn {

enum class FrameKind { Base, Joint, Link, Body, Port, Other };
const char* toString(FrameKind k);

// A named frame fixed to a body.
struct Frame {
  std::string name;
  int body = 0;         // body the frame is fixed to
  Transform placement;  // body_T_frame
  FrameKind kind = FrameKind::Other;
  int node = -1;  // Model::node_parent: where it hangs in the description
};

// A linear spring-damper between two points fixed to bodies.
struct SpringElement {
  std::string name;
  int body_a = 0, body_b = 0;
  Vector3 point_a = Vector3::Zero(), point_b = Vector3::Zero();  // in body axes
  double stiffness = 0.0, rest_length = 0.0, damping = 0.0;
};

// A constant external force and torque on a point of a body.
struct LoadElement {
  std::string name;
  int body = 0;
  Transform placement;  // body_T_point (the frame the load is attached to)
  Vector3 force = Vector3::Zero(), torque = Vector3::Zero();
  bool world_axes = true;  // force and torque in world axes, else in the frame's axes
};

// A mimic coupling as written (URDF <mimic>, Joint::couple, YAML `mimic:`):
// q[joint] = multiplier * q[mimicked] + offset. compile() resolves it into a
// JointCoupling unless CompileOptions::couple_mimics is false.
struct MimicRecord {
  std::string joint;
  std::string mimicked;
  double multiplier = 1.0;
  double offset = 0.0;
};

// A joint whose coordinate follows another's (a mimic joint or a coupled
// drive): q_tree[q] = ratio * q[q_master] + offset, v_tree[v] = ratio * v[v_master].
// Chains of mimics are resolved to the independent joint at their end.
struct JointCoupling {
  int body = 0;                    // body of the coupled joint
  int master = 0;                  // body of the independent joint it follows
  int q = 0, v = 0;                // its entries in the tree coordinates (>= nq, >= nv)
  int q_master = 0, v_master = 0;  // the master's entries in q, v
  double ratio = 1.0, offset = 0.0;
};

// What a loop-closing element keeps: a connecting rod its end points' distance
// (one constraint), a spherical cut joint their coincidence (three), a rigid
// cut joint its two frames' coincidence (six), a revolute cut joint the
// points' coincidence and its frames' z axes together (five), a universal cut
// joint the points' coincidence and frame a's x axis perpendicular to frame
// b's y axis (four).
enum class ConstraintKind : std::uint8_t { Distance, Spherical, Rigid, Revolute, Universal };
// "connecting rod", "spherical cut joint", "rigid cut joint", ...
const char* toString(ConstraintKind k);

// A kinematic loop closed by a loop-closing element (a connecting rod or a cut
// joint) between point_a on body_a and point_b on body_b: `rows` constraints
// on the loop's dependent joints. Loops are solved by ClosureGroup, in
// Model::loops order; their constraints are stacked in that order.
struct LoopClosure {
  std::string rod;  // name of the element (connecting rod or cut joint)
  ConstraintKind kind = ConstraintKind::Distance;
  int rows = 1;  // constraints: 1 (distance), 3 (spherical), 4 (universal), 5 (revolute), 6 (rigid)
  int row = 0;   // its first row among all the loops' constraints
  int body_a = 0, body_b = 0;
  Vector3 point_a = Vector3::Zero(), point_b = Vector3::Zero();      // rod ends in body axes
  Matrix3 rot_a = Matrix3::Identity(), rot_b = Matrix3::Identity();  // element frames' axes
  double length = 0.0;                                               // m
  int group = 0;                                                     // ClosureGroup that solves it
  int joint = 0;               // body of the dependent joint matched to it (the one it solves
                               // when its group is analytic)
  int joint_side = 1;          // +1: the joint moves end a (it supports body_a), -1: end b
  int lca = 0;                 // lowest common ancestor of body_a and body_b
  std::vector<int> path;       // bodies of the loop: body_a and body_b up to the lca (excluded)
  std::vector<int> path_side;  // per path body: +1 on end a's side, -1 on end b's
  int branch = 1;  // analytic groups: which root of the closure equation (chosen at assembly)
  // A uniform slender rod of `mass` is three point masses: mass/6 at each end
  // (added to body_a's and body_b's inertia) and 2 mass/3 at its middle, which
  // moves with the mean of the ends (this term, in the algorithms).
  double mass = 0.0;             // kg
  int node_a = -1, node_b = -1;  // Model::node_parent: where the two ends hang
};

// Loops that are solved together: a block of the loop analysis (its loops
// contain each other's dependent joints), solved after the blocks whose
// dependent joints its loops contain. A block of one rod and one revolute or
// prismatic joint, on a loop of one-coordinate joints, is solved in closed
// form; every other block by Newton's method on its constraints (numeric).
struct ClosureGroup {
  bool analytic = false;
  int first_loop = 0, nloops = 0;  // Model::loops[first_loop, first_loop + nloops)
  std::vector<int> bodies;         // the dependent joints it solves
  std::vector<int> offset;         // per body: first of its entries in the group's unknowns
  int ndofs = 0;                   // unknowns (the bodies' velocity entries)
  int row = 0;                     // its first constraint (Model::loops[first_loop].row)
  int rows = 0;                    // its loops' constraints, >= ndofs
  // The ndofs constraints it solves for its unknowns (group rows, ascending),
  // chosen at the assembly; the others are redundant there (a planar loop
  // closed by a rigid cut keeps 3 of its 6) and are checked, not solved.
  std::vector<int> keep;
  std::vector<int> keep_pos;  // per group row: its index in keep, -1 if redundant
  int dep_row = 0;            // its first entry among the kept constraints of all groups
  std::vector<int> needs;     // groups solving dependent joints on its loops (earlier ones)
  double scale = 1.0;         // characteristic length (m): the longest rod
  // Numeric groups: sign of det K_d (the constraint Jacobian over its own
  // unknowns) at the assembly. It cannot change without passing a singular
  // configuration, so a solution of the other sign is on another branch.
  int det_sign = 0;
};

// A named component's kinematic parameters as written, for calibration
// (frameComponentParameterJacobian): columns `col .. col + ncols() - 1`.
//   Placement (6: x y z rx ry rz) of a Base, Link, Link port or FixedJoint:
//     placement.p += d (frame_a axes), placement.R = placement.R exp([r]) (frame_b axes);
//     everything below its node moves.
//   Axis (2) of a revolute, prismatic or screw joint: the unit axis a (frame_a
//     axes) becomes normalize(a + e1 u1 + e2 u2), u1 the coordinate axis least
//     aligned with a made orthogonal to it (x before y before z on ties), u2 = a x u1.
//   Length (1) of a connecting rod.
//   Offset (1) of an independent revolute, prismatic or screw joint, or of an
//     actuated rod's length (Joint::setOffset): the joint moves by q + offset.
enum class ComponentParameterKind : std::uint8_t { Placement, Axis, Length, Offset };
struct ComponentParameter {
  std::string component;  // full name
  ComponentParameterKind kind = ComponentParameterKind::Placement;
  int body = 0;         // body it is merged into (Axis: the joint's body)
  Transform frame_a;    // Placement: body_T_frame_a
  Transform placement;  // Placement: frame_a_T_frame_b (or the port)
  int node = -1;        // Placement: the node of its frame_b (or port)
  Vector3 u1 = Vector3::Zero(), u2 = Vector3::Zero();  // Axis: the two directions
  int loop = -1;                                       // Length: index in Model::loops
  double offset = 0.0;  // Axis, Offset: the joint's offset (folded into its placement)
  int col = 0;          // first column
  int ncols() const {
    return kind == ComponentParameterKind::Placement ? 6
           : kind == ComponentParameterKind::Axis    ? 2
                                                     : 1;
  }
};

// The mass properties of a named Link or Body as written (in its frame_a),
// merged into `body` at `frame_a` (body_T_frame_a), or the mass of a named
// connecting rod (loop >= 0, body -1: its mass is its only parameter). For the
// torque sensitivities per component (jointTorqueComponentDerivative).
struct MassComponent {
  std::string component;  // full name
  int body = 0;
  Transform frame_a;
  double mass = 0.0;
  Vector3 com = Vector3::Zero();      // in frame_a
  Matrix3 inertia = Matrix3::Zero();  // about the centre of mass, frame_a axes
  int loop = -1;                      // a connecting rod: index in Model::loops
};

// How compile() closes loops.
enum class ClosureMethod : std::uint8_t {
  Auto,    // in closed form where a block allows it, else numerically
  Numeric  // every block numerically (a check of the closed forms, and an escape hatch)
};

struct Model {
  std::string name;
  // A number unique to each compile() in this process (copies keep it): the
  // Data made from a model carries it, and the algorithms check the two match.
  std::uint64_t id = 0;
  int nbodies = 1;  // bodies including the world (body 0)
  int nq = 0;       // configuration size: the independent coordinates
  int nv = 0;       // velocity size (degrees of freedom)
  // Tree coordinates: one entry for every joint of the tree, independent or
  // not; the first nq (nv) are q (v) themselves, the coupled joints' follow.
  int nq_tree = 0;
  int nv_tree = 0;
  Vector3 gravity{0.0, 0.0, -9.81};

  // --- per body (nbodies); index 0 is the world and has no joint ---
  std::vector<int> parent;            // parent body, -1 for the world
  std::vector<JointType> joint_type;  // motion of the joint into the body
  std::vector<Vector3> axis;          // unit joint axis in the joint frame
  std::vector<double> pitch;          // screw pitch, m/rad
  std::vector<Transform> placement;   // parent_T_joint: joint frame in the parent body
  std::vector<Inertia> inertia;       // all mass rigidly attached to the body, body frame
  std::vector<int> idx_q;             // first index of the joint in the tree q (< nq: in q itself)
  std::vector<int> idx_v;             // first index of the joint in the tree v (< nv: in v itself)
  std::vector<int> nq_joint;          // q entries of the joint
  std::vector<int> nv_joint;          // v entries of the joint
  std::vector<std::string> joint_names;  // name of the joint into each body ("" for world)
  std::vector<std::string> body_names;   // name of each body (first link after the joint)
  std::vector<JointLimits> limits;       // of the joint into each body
  // Joint drives and springs (1-coordinate joints; zero otherwise), per body:
  std::vector<double> armature;    // reflected rotor inertia ratio^2 * J_rotor
  std::vector<double> gear_ratio;  // recorded for users (motor / joint)
  std::vector<double> damping;     // viscous friction + spring damping
  std::vector<double> coulomb;     // Coulomb friction magnitude
  std::vector<double> stiffness;   // joint spring stiffness
  std::vector<double> rest;        // joint spring rest position
  // Joints from the world to body i, i included (0 for the world). The
  // supporting bodies themselves are found by walking `parent` (O(depth),
  // nothing stored per pair: a 10,000-joint chain would need 5e7 entries);
  // detail::supportRootFirst lists them root first.
  std::vector<int> depth;  // (nbodies)

  // --- force elements ---
  std::vector<SpringElement> springs;
  std::vector<LoadElement> loads;
  bool hasBodyForceElements() const { return !springs.empty() || !loads.empty(); }

  // --- frames ---
  std::vector<Frame> frames;
  // --- coupled joints (nq_tree - nq of them) ---
  std::vector<JointCoupling> couplings;
  // --- closed loops, in solution order (grouped by ClosureGroup) ---
  std::vector<LoopClosure> loops;
  std::vector<ClosureGroup> closure_groups;
  std::vector<int> loop_of;   // analytic loop solving the body's joint, -1 if none (nbodies)
  std::vector<int> group_of;  // group solving the body's joint, -1 if none (nbodies)
  int closure_rows = 0;       // the loops' constraints
  int closure_dofs = 0;       // the dependent coordinates (= the kept constraints)
  // The assembly configuration: the tree coordinates the loops were closed at
  // by compile() (every independent joint at its neutral value), and G_tree
  // there. The numeric closure starts from it (Data::closure.q_ref).
  VectorX assembly_q_tree;
  MatrixX assembly_G;
  // Newton iterations a numeric block may take before its closure fails.
  int closure_max_iterations = 30;

  // Tree coordinates differ from q: mimic couplings or loop-dependent joints.
  bool hasCouplings() const { return !couplings.empty() || !loops.empty(); }
  // The body's joint has no entry in q: coupled to another, or solved by a loop.
  bool isCoupled(int body) const { return body > 0 && idx_v[body] >= nv; }
  bool isDependent(int body) const { return body > 0 && group_of[body] >= 0; }
  bool hasMassiveRods() const {
    for (const LoopClosure& l : loops)
      if (l.mass > 0.0) return true;
    return false;
  }

  // --- components as written (parameters per component) ---
  // The description is a tree of nodes, one per output connector walked (a
  // component's frame_b or a Link port; the base's frame_b is node 0): what
  // hangs below a node moves with the placement of the component owning it.
  std::vector<int> node_parent;                          // -1 for node 0
  std::vector<ComponentParameter> component_parameters;  // named components, in tree order
  std::vector<std::string> component_parameter_names;    // one per column: "l1.x", "r1.axis1", ...
  std::vector<MassComponent> mass_components;            // named Links and Bodies, in tree order
  // Column of a kinematic parameter ("l1.rz"); index of a component's entry in
  // component_parameters ("l1") or in mass_components ("payload"). Each throws
  // ArgumentError listing the names.
  int componentParameterId(const std::string& name) const;
  int componentId(const std::string& component) const;
  int massComponentId(const std::string& component) const;
  // Whether `node` is `ancestor` or hangs below it.
  bool nodeBelow(int node, int ancestor) const {
    for (; node >= 0; node = node_parent[static_cast<size_t>(node)])
      if (node == ancestor) return true;
    return false;
  }

  // --- records ---
  std::vector<MimicRecord> mimics;    // as written, coupled or not (URDF export)
  std::vector<std::string> warnings;  // non-fatal findings of compile (e.g. lenient inertia)

  int njoints() const { return nbodies - 1; }
  // Index of the frame called `name`; throws ArgumentError listing the frames.
  int frameId(const std::string& name) const;
  bool hasFrame(const std::string& name) const;
  // Body whose joint is called `name`; throws ArgumentError.
  int jointId(const std::string& name) const;
  // Names of the independent joints in q order (one per joint, free-flyers
  // included; coupled joints are not in q).
  std::vector<std::string> jointNamesInOrder() const;
  // Every mass of the model, including what is rigidly fixed to the world (body 0).
  double totalMass() const;
  // The mass that joints move: bodies 1.. (Pinocchio's computeTotalMass).
  double movingMass() const;
};

}  // namespace modyn
