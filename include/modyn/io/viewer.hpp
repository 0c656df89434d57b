#pragma once
// The web viewer: one self-contained HTML file (three.js bundled in at build
// time, no network needed to open it) that draws a model with poses computed
// here by modyn's own kinematics, loops closed included. The page never
// computes kinematics itself: it multiplies the transforms written into it.
//
//   ViewerOptions o; o.urdf_path = "ur5.urdf";       // visuals and meshes, if any
//   writeViewerHtml(robot.model(), o, "ur5.html");   // or buildViewerScene + writeViewerHtml
//
// docs/cli.md (`modyn view`) describes the page.
#include <string>
#include <vector>

#include "modyn/compile/model.hpp"

namespace modyn {

// A triangle mesh read from a mesh file (STL, COLLADA, ...), in the file's units.
struct TriangleMesh {
  std::vector<float> vertices;  // 9 per triangle: x y z of its three corners
  std::size_t triangles() const { return vertices.size() / 9; }
};
// Reads an STL file. Throws ParseError ("file:offset: what", the byte offset
// of the problem) for a malformed file, Error when it cannot be read.
TriangleMesh readStl(const std::string& path);
TriangleMesh readStlString(const std::string& bytes, const std::string& source_name = "<string>");
// Reads any other mesh format with Assimp (COLLADA .dae, OBJ, PLY, glTF, ...),
// the file's node transforms applied and its nodes merged into one triangle
// list. A COLLADA <unit> is applied (lengths in metres); its <up_axis> is
// ignored, as ROS tools do: the mesh is in its link's axes. Throws ParseError
// for a file Assimp cannot read or one without triangles, and Error when
// modyn was built without Assimp (meshFormatsAvailable() is then false).
TriangleMesh readMeshFile(const std::string& path);
bool meshFormatsAvailable();
// readStl for a .stl file (any case), readMeshFile for the rest.
TriangleMesh readMesh(const std::string& path);

// A shape drawn fixed to a body, in body axes.
struct ViewerShape {
  enum class Kind { Box, Cylinder, Sphere, Capsule, Mesh };
  Kind kind = Kind::Box;
  Transform placement;             // body_T_shape (a cylinder's axis is its z)
  Vector3 size = Vector3::Zero();  // box: edge lengths; cylinder: radius, -, length; sphere: radius
  Vector3 end = Vector3::Zero();   // capsule: from placement.p to `end` (body axes), radius size.x
  Vector3 scale = Vector3::Ones();  // mesh
  TriangleMesh mesh;                // mesh, in shape axes before `scale`
  bool visual = false;  // from a URDF <visual> (else derived from the joints and the inertia)
};

// One position of every body: world_T_body, body 0 (the world) first.
using ViewerPoses = std::vector<Transform>;

// A slider of the page, for one 1-coordinate independent joint, sampled at
// `samples` values evenly over [lower, upper] (the limits, else +-pi or +-1 m).
struct ViewerSlider {
  std::string joint;
  int body = 0;     // body of the joint
  int q_index = 0;  // its entry in q
  double lower = 0, upper = 0, base = 0;
  int samples = 0;
  // Open trees: parent_T_body of every body the joint moves (its own, and
  // the joints coupled to it), per sample: local[k][j] for body bodies[j].
  std::vector<int> bodies;
  std::vector<std::vector<Transform>> local;
  // Models with loops: every body's world pose per sample with the other
  // joints at the base configuration; `closed[k]` false where the loops did
  // not close (the page keeps the previous picture there).
  std::vector<ViewerPoses> world;
  std::vector<char> closed;
};

// What the page draws, all computed by modyn.
struct ViewerScene {
  std::string name;
  bool loops = false;  // sliders sweep whole poses (one at a time), else compose local factors
  std::vector<std::string> body_names;           // per body (0: the world)
  std::vector<int> parent;                       // per body (-1 for the world)
  std::vector<std::vector<ViewerShape>> shapes;  // per body
  std::vector<char> has_visuals;      // per body: its URDF visuals replace the joint capsules
  VectorX q;                          // the base configuration
  ViewerPoses base;                   // world_T_body at q
  std::vector<Transform> base_local;  // parent_T_body at q
  struct Frame {
    std::string name;
    int body = 0;
    Transform placement;  // body_T_frame
  };
  std::vector<Frame> frames;
  struct Axis {
    std::string joint;
    int body = 0;
    Vector3 axis = Vector3::UnitZ();  // in body axes, at the body origin
    bool prismatic = false;
  };
  std::vector<Axis> axes;
  struct Loop {
    std::string name;
    std::string kind;  // toString(ConstraintKind)
    int body_a = 0, body_b = 0;
    Vector3 point_a = Vector3::Zero(), point_b = Vector3::Zero();  // body axes
  };
  std::vector<Loop> loops_drawn;
  std::vector<ViewerSlider> sliders;
  std::vector<double> times;            // trajectory samples
  std::vector<ViewerPoses> trajectory;  // per sample
  std::vector<Vector3> points;          // a point cloud
  double scale = 1.0;                   // m: the model's extent, for sizes and the camera
  std::vector<std::string> warnings;    // missing meshes, skipped formats, ...
};

struct ViewerOptions {
  VectorX q;  // base configuration (empty: the assembly configuration, neutral without loops)
  std::string urdf_path;        // the model's URDF: its <visual> geometry (empty: none)
  std::string trajectory_path;  // a CSV as `modyn simulate` writes (TrajectoryCsv)
  // Or the trajectory itself (when trajectory_path is empty): times and q's.
  std::vector<double> trajectory_t;
  std::vector<VectorX> trajectory_q;
  std::string points_path;  // a PLY point cloud as `modyn workspace` writes
  int tree_samples = 121;   // slider samples, open trees
  int loop_samples = 41;    // slider samples, models with loops (whole poses)
};

// Everything the page draws. Throws ArgumentError for a q of the wrong size,
// Error (file:line) for an unreadable or malformed trajectory or point file.
// A missing or unreadable mesh is a warning and the link gets the derived
// geometry instead.
ViewerScene buildViewerScene(const Model& model, const ViewerOptions& options = {});

// Reads the <visual> elements of a URDF file as shapes per link name (link
// origin axes); meshes are read (STL) relative to the file's folder.
// Problems with a mesh are warnings appended to `warnings`.
struct UrdfVisual {
  std::string link;
  ViewerShape shape;
};
std::vector<UrdfVisual> readUrdfVisuals(const std::string& urdf_path,
                                        std::vector<std::string>& warnings);

// The page's data (JSON) and the whole HTML page.
std::string viewerSceneJson(const ViewerScene& scene);
std::string viewerHtml(const ViewerScene& scene);
// Whether this build carries the page's script (built with node and npm).
bool viewerAvailable();
void writeViewerHtml(const ViewerScene& scene, const std::string& path);
void writeViewerHtml(const Model& model, const ViewerOptions& options, const std::string& path);

}  // namespace modyn
