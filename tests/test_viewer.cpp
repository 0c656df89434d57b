// The web viewer's data (modyn/io/viewer.hpp): the poses the page composes or
// looks up against forwardKinematics, the STL and COLLADA readers, the URDF visuals and the
// files it reads back (trajectory CSV, PLY). The page itself is tested in a
// browser by tools/modyn/tests/view_tests.py.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "modyn/io/point_cloud.hpp"
#include "modyn/io/trajectory_csv.hpp"
#include "modyn/io/viewer.hpp"
#include "modyn/modyn.hpp"
#include "support/test_models.hpp"

namespace modyn {
namespace {

std::string viewerTestPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("modyn_test_viewer_" + name)).string();
}

void writeViewerTestFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

double viewerPoseError(const Transform& a, const Transform& b) {
  return std::max((a.R - b.R).cwiseAbs().maxCoeff(), (a.p - b.p).cwiseAbs().maxCoeff());
}

double viewerSample(const ViewerSlider& s, int k) {
  return s.lower + (s.upper - s.lower) * k / static_cast<double>(s.samples - 1);
}

// The page's composition of an open tree: world_T_body = world_T_parent *
// parent_T_body, each factor the base one or its joint slider's sample.
ViewerPoses composeViewerTree(const ViewerScene& scene, const std::vector<int>& at) {
  std::vector<Transform> local = scene.base_local;
  for (std::size_t k = 0; k < scene.sliders.size(); ++k)
    for (std::size_t j = 0; j < scene.sliders[k].bodies.size(); ++j)
      local[static_cast<std::size_t>(scene.sliders[k].bodies[j])] =
          scene.sliders[k].local[static_cast<std::size_t>(at[k])][j];
  ViewerPoses world(local.size());
  world[0] = scene.base[0];
  for (std::size_t i = 1; i < local.size(); ++i)
    world[i] = world[static_cast<std::size_t>(scene.parent[i])] * local[i];
  return world;
}

// Every slider at random samples together: the composed poses are FK's there.
void expectTreeCompositionIsFk(const Model& model, const ViewerScene& scene, int trials) {
  std::mt19937_64 rng(7);
  Data data(model);
  for (int trial = 0; trial < trials; ++trial) {
    std::vector<int> at;
    VectorX q = scene.q;
    for (const ViewerSlider& s : scene.sliders) {
      at.push_back(std::uniform_int_distribution<int>(0, s.samples - 1)(rng));
      q(s.q_index) = viewerSample(s, at.back());
    }
    forwardKinematics(model, data, q);
    const ViewerPoses world = composeViewerTree(scene, at);
    for (int i = 0; i < model.nbodies; ++i)
      EXPECT_LT(viewerPoseError(world[static_cast<std::size_t>(i)],
                                data.oMi[static_cast<std::size_t>(i)]),
                1e-12)
          << model.body_names[static_cast<std::size_t>(i)] << " trial " << trial;
  }
}

TEST(Viewer, Ur5BasePosesAndComposedSlidersAreForwardKinematics) {
  const auto robot = loadUrdf(test::sharedPath("robots/ur5.urdf"));
  const Model& model = robot->model();
  ViewerOptions o;
  o.q = (VectorX(6) << 0.3, -1.1, 0.8, -0.4, 1.3, 0.2).finished();
  const ViewerScene scene = buildViewerScene(model, o);
  Data data(model);
  forwardKinematics(model, data, o.q);
  ASSERT_EQ(scene.base.size(), static_cast<std::size_t>(model.nbodies));
  for (std::size_t i = 0; i < scene.base.size(); ++i)
    EXPECT_LT(viewerPoseError(scene.base[i], data.oMi[i]), 1e-15);
  EXPECT_FALSE(scene.loops);
  ASSERT_EQ(scene.sliders.size(), 6u);
  for (const ViewerSlider& s : scene.sliders) {
    EXPECT_EQ(s.samples, 121);
    EXPECT_EQ(s.bodies.size(), 1u);  // no mimics: each joint moves its own body
  }
  expectTreeCompositionIsFk(model, scene, 50);
  // No visuals in this URDF: every link with mass is drawn as its inertia box.
  for (int i = 1; i < model.nbodies; ++i) {
    ASSERT_FALSE(scene.shapes[static_cast<std::size_t>(i)].empty());
    EXPECT_EQ(scene.shapes[static_cast<std::size_t>(i)][0].kind, ViewerShape::Kind::Box);
  }
}

TEST(Viewer, MimicJointsMoveWithTheirMastersSlider) {
  const std::string urdf = R"(<robot name="mimic">
  <link name="base"/>
  <link name="a"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="b"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="c"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><origin xyz="0 0 0.3"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="j2" type="prismatic"><parent link="a"/><child link="b"/><origin xyz="0.2 0 0" rpy="0.3 0 0"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.1" effort="1" velocity="1"/></joint>
  <joint name="j3" type="prismatic"><parent link="a"/><child link="c"/><origin xyz="-0.2 0 0"/>
    <axis xyz="1 0 0"/><limit lower="-0.1" upper="0" effort="1" velocity="1"/>
    <mimic joint="j2" multiplier="-1" offset="0.01"/></joint>
</robot>)";
  const auto robot = loadUrdfString(urdf);
  const Model& model = robot->model();
  const ViewerScene scene = buildViewerScene(model);
  ASSERT_EQ(scene.sliders.size(), 2u);  // j1 and j2: j3 has no coordinate of its own
  EXPECT_EQ(scene.sliders[1].joint, "j2");
  EXPECT_EQ(scene.sliders[1].bodies.size(), 2u);  // j2's body and j3's
  EXPECT_EQ(scene.sliders[1].lower, 0.0);
  EXPECT_EQ(scene.sliders[1].upper, 0.1);
  expectTreeCompositionIsFk(model, scene, 50);
}

TEST(Viewer, PalletizerSweepsAreClosedLoopForwardKinematics) {
  const auto robot = loadYaml(test::sourcePath("models/palletizer.yaml"));
  const Model& model = robot->model();
  ViewerOptions o;
  o.loop_samples = 9;
  const ViewerScene scene = buildViewerScene(model, o);
  EXPECT_TRUE(scene.loops);
  EXPECT_EQ(scene.loops_drawn.size(), model.loops.size());
  ASSERT_EQ(scene.sliders.size(), static_cast<std::size_t>(model.nv));
  Data data(model);
  int closed = 0;
  for (const ViewerSlider& s : scene.sliders) {
    for (int k = 0; k < s.samples; ++k) {
      if (!s.closed[static_cast<std::size_t>(k)]) continue;
      ++closed;
      VectorX q = scene.q;
      q(s.q_index) = viewerSample(s, k);
      Data fresh(model);  // from the assembly configuration, not the sweep's continuation
      forwardKinematics(model, fresh, q);
      for (std::size_t i = 0; i < fresh.oMi.size(); ++i)
        EXPECT_LT(viewerPoseError(s.world[static_cast<std::size_t>(k)][i], fresh.oMi[i]), 1e-9)
            << s.joint << " sample " << k << " body " << model.body_names[i];
    }
  }
  // Each joint's sweep closes at least around the base configuration.
  EXPECT_GE(closed, static_cast<int>(scene.sliders.size()));
}

// The mass and principal moments of a box of sides a, b, c give back a, b, c.
TEST(Viewer, InertiaBoxHasTheInertiasSides) {
  const double m = 2.0, a = 0.3, b = 0.1, c = 0.05;
  std::ostringstream urdf;
  urdf.precision(17);
  urdf << R"(<robot name="box"><link name="base"/><link name="l"><inertial><mass value=")" << m
       << R"("/><origin xyz="0.1 0.2 0.3"/><inertia ixx=")" << m * (b * b + c * c) / 12
       << R"(" iyy=")" << m * (a * a + c * c) / 12 << R"(" izz=")" << m * (a * a + b * b) / 12
       << R"(" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tip"/>
  <joint name="j" type="revolute"><parent link="base"/><child link="l"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="fixed" type="fixed"><parent link="l"/><child link="tip"/><origin xyz="2 0 0"/></joint>
  </robot>)";
  const auto robot = loadUrdfString(urdf.str());
  const ViewerScene scene = buildViewerScene(robot->model());
  // The link is 2 m long (to its tip frame): the box's sides are not capped.
  ASSERT_EQ(scene.shapes[1].size(), 2u);  // the box, and a capsule to the tip
  EXPECT_EQ(scene.shapes[1][1].kind, ViewerShape::Kind::Capsule);
  const ViewerShape& box = scene.shapes[1][0];
  EXPECT_EQ(box.kind, ViewerShape::Kind::Box);
  EXPECT_LT((box.placement.p - Vector3(0.1, 0.2, 0.3)).norm(), 1e-12);
  // Sides along the box's axes, in world terms: R * diag(size) * R^T is diag(a, b, c)^2.
  const Matrix3 S =
      box.placement.R * box.size.cwiseProduct(box.size).asDiagonal() * box.placement.R.transpose();
  EXPECT_LT((S - Vector3(a * a, b * b, c * c).asDiagonal().toDenseMatrix()).norm(), 1e-12);
}

// A tetrahedron as ASCII and as binary STL.
const float kTetra[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, 3}};
const int kTetraFaces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

std::string tetraAscii() {
  std::ostringstream s;
  s << "solid tetra\n";
  for (const auto& f : kTetraFaces) {
    s << "  facet normal 0 0 0\n    outer loop\n";
    for (const int v : f)
      s << "      vertex " << kTetra[v][0] << " " << kTetra[v][1] << " " << kTetra[v][2] << "\n";
    s << "    endloop\n  endfacet\n";
  }
  s << "endsolid tetra\n";
  return s.str();
}

std::string tetraBinary() {
  std::string b(80, ' ');
  b.replace(0, 5, "solid");  // a binary file may start with "solid": the size tells
  const std::uint32_t n = 4;
  b.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& f : kTetraFaces) {
    const float normal[3] = {0, 0, 0};
    b.append(reinterpret_cast<const char*>(normal), 12);
    for (const int v : f) b.append(reinterpret_cast<const char*>(kTetra[v]), 12);
    b.append(2, '\0');
  }
  return b;
}

TEST(Viewer, StlAsciiAndBinaryGiveTheSameTriangles) {
  const TriangleMesh a = readStlString(tetraAscii(), "tetra.stl");
  const TriangleMesh b = readStlString(tetraBinary(), "tetra_binary.stl");
  ASSERT_EQ(a.triangles(), 4u);
  ASSERT_EQ(b.triangles(), 4u);
  EXPECT_EQ(a.vertices, b.vertices);
  int k = 0;
  for (const auto& f : kTetraFaces)
    for (const int v : f)
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(a.vertices[static_cast<std::size_t>(k++)], kTetra[v][c]);
}

std::string viewerErrorOf(const std::string& bytes) {
  try {
    readStlString(bytes, "bad.stl");
  } catch (const ParseError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Viewer, MalformedStlNamesTheByteOffset) {
  std::string text = tetraAscii();
  const std::size_t at = text.find("vertex 1 0 0") + 7;
  text.replace(at, 1, "x");
  EXPECT_EQ(viewerErrorOf(text),
            "bad.stl:" + std::to_string(at) + ": expected a number, found 'x'");
  std::string cut = tetraAscii();
  cut.resize(cut.find("endsolid"));
  EXPECT_EQ(viewerErrorOf(cut),
            "bad.stl:" + std::to_string(cut.size()) + ": ASCII STL ends before 'endsolid'");
  std::string bin = tetraBinary();
  bin.resize(bin.size() - 10);
  bin[0] = 'x';  // not "solid": binary by its header
  EXPECT_EQ(viewerErrorOf(bin),
            "bad.stl:" + std::to_string(bin.size()) +
                ": binary STL ends early: 4 triangles need 284 bytes, the file has 274");
  EXPECT_NE(viewerErrorOf("hello").find("bad.stl:0: not an STL file"), std::string::npos);
  std::string nan = tetraBinary();
  nan[0] = 'x';
  const float inf = std::numeric_limits<float>::infinity();
  std::memcpy(&nan[84 + 50 + 12 + 4], &inf, 4);
  EXPECT_EQ(viewerErrorOf(nan), "bad.stl:" + std::to_string(84 + 50 + 12 + 4) +
                                    ": triangle 1 has a coordinate that is not finite");
}

// The tetrahedron again as COLLADA, in millimetres (<unit meter="0.001">),
// Z up, under a node turned 90 degrees about z and moved by (10, 20, 30) mm,
// and a unit square in a second node as a 4-sided <polylist> (triangulated).
std::string tetraCollada() {
  std::ostringstream s;
  s << R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="millimeter" meter="0.001"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="tetra" name="tetra"><mesh>
      <source id="tetra-pos"><float_array id="tetra-pos-array" count="12">)";
  for (const auto& v : kTetra) s << 1000 * v[0] << " " << 1000 * v[1] << " " << 1000 * v[2] << " ";
  s << R"(</float_array>
        <technique_common><accessor source="#tetra-pos-array" count="4" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <vertices id="tetra-vtx"><input semantic="POSITION" source="#tetra-pos"/></vertices>
      <triangles count="4"><input semantic="VERTEX" source="#tetra-vtx" offset="0"/><p>)";
  for (const auto& f : kTetraFaces) s << f[0] << " " << f[1] << " " << f[2] << " ";
  s << R"(</p></triangles>
    </mesh></geometry>
    <geometry id="square" name="square"><mesh>
      <source id="square-pos"><float_array id="square-pos-array" count="12">0 0 0 1000 0 0 1000 1000 0 0 1000 0</float_array>
        <technique_common><accessor source="#square-pos-array" count="4" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <vertices id="square-vtx"><input semantic="POSITION" source="#square-pos"/></vertices>
      <polylist count="1"><input semantic="VERTEX" source="#square-vtx" offset="0"/><vcount>4</vcount><p>0 1 2 3</p></polylist>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene">
      <node id="turned"><translate>10 20 30</translate><rotate>0 0 1 90</rotate>
        <instance_geometry url="#tetra"/></node>
      <node id="flat"><instance_geometry url="#square"/></node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";
  return s.str();
}

TEST(Viewer, ColladaMeshIsInMetresWithItsNodeTransformsAndNoUpAxisTurn) {
  if (!meshFormatsAvailable()) GTEST_SKIP() << "built without Assimp";
  const std::string path = viewerTestPath("tetra.dae");
  writeViewerTestFile(path, tetraCollada());
  const TriangleMesh mesh = readMesh(path);
  // The tetrahedron's 4 triangles, then the square's 2 (the node order).
  ASSERT_EQ(mesh.triangles(), 6u);
  const TriangleMesh stl = readStlString(tetraAscii(), "tetra.stl");
  for (std::size_t k = 0; k < stl.vertices.size(); k += 3) {
    // Rz(90) (x, y, z) + t, in metres: (-y, x, z) + (0.01, 0.02, 0.03).
    EXPECT_NEAR(mesh.vertices[k], -stl.vertices[k + 1] + 0.01F, 1e-6) << k;
    EXPECT_NEAR(mesh.vertices[k + 1], stl.vertices[k] + 0.02F, 1e-6) << k;
    EXPECT_NEAR(mesh.vertices[k + 2], stl.vertices[k + 2] + 0.03F, 1e-6) << k;
  }
  // The square: two triangles of corners of the 1 m square, areas summing to 1 m^2.
  double area = 0;
  for (std::size_t t = 4; t < 6; ++t) {
    Vector3 c[3];
    for (int v = 0; v < 3; ++v) {
      for (int i = 0; i < 3; ++i)
        c[v][i] =
            mesh.vertices[9 * t + 3 * static_cast<std::size_t>(v) + static_cast<std::size_t>(i)];
      EXPECT_NEAR(c[v].z(), 0.0, 1e-9);
      EXPECT_NEAR(std::min(std::abs(c[v].x()), std::abs(c[v].x() - 1)), 0.0, 1e-6);
      EXPECT_NEAR(std::min(std::abs(c[v].y()), std::abs(c[v].y() - 1)), 0.0, 1e-6);
    }
    area += 0.5 * (c[1] - c[0]).cross(c[2] - c[0]).norm();
  }
  EXPECT_NEAR(area, 1.0, 1e-6);
  // A .stl name goes to the STL reader (by its extension): a missing one is an Error.
  EXPECT_THROW(readMesh(viewerTestPath("no_such.stl")), Error);
  std::filesystem::remove(path);
}

TEST(Viewer, MalformedColladaIsAParseErrorNamingTheFile) {
  if (!meshFormatsAvailable()) GTEST_SKIP() << "built without Assimp";
  const std::string path = viewerTestPath("broken.dae");
  std::string text = tetraCollada();
  text.resize(text.size() / 2);  // cut in the middle of the XML
  writeViewerTestFile(path, text);
  try {
    readMesh(path);
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  // A valid COLLADA file without geometry: no triangles.
  writeViewerTestFile(path, R"(<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <library_visual_scenes><visual_scene id="s"><node id="n"/></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)");
  try {
    readMesh(path);
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

const char* const kVisualUrdf = R"(<robot name="vis">
  <link name="base"><visual><geometry><box size="0.4 0.4 0.1"/></geometry></visual></link>
  <link name="a">
    <inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.1" rpy="0 0 0.5"/><geometry><mesh filename="package://vis/meshes/tetra.stl" scale="0.1 0.1 0.1"/></geometry></visual>
    <visual><geometry><cylinder radius="0.05" length="0.2"/></geometry></visual>
  </link>
  <link name="b">
    <inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><geometry><mesh filename="missing.stl"/></geometry></visual>
  </link>
  <link name="c">
    <inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><geometry><mesh filename="c.dae"/></geometry></visual>
  </link>
  <joint name="ja" type="revolute"><parent link="base"/><child link="a"/><origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="jb" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.3"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="jc" type="revolute"><parent link="b"/><child link="c"/><origin xyz="0 0 0.3"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>)";

TEST(Viewer, UrdfVisualsMeshesAndMissingMeshes) {
  const std::filesystem::path dir = viewerTestPath("visuals");
  std::filesystem::create_directories(dir / "meshes");
  writeViewerTestFile((dir / "meshes" / "tetra.stl").string(), tetraBinary());
  writeViewerTestFile((dir / "c.dae").string(), tetraCollada());
  const std::string urdf = (dir / "vis.urdf").string();
  writeViewerTestFile(urdf, kVisualUrdf);
  const auto robot = loadUrdf(urdf);
  const Model& model = robot->model();
  ViewerOptions o;
  o.urdf_path = urdf;
  const ViewerScene scene = buildViewerScene(model, o);
  // base: its box on the world body; a: the mesh and the cylinder, placed by their origins.
  ASSERT_EQ(scene.shapes[0].size(), 1u);
  EXPECT_EQ(scene.shapes[0][0].kind, ViewerShape::Kind::Box);
  EXPECT_TRUE(scene.has_visuals[0]);
  ASSERT_EQ(scene.shapes[1].size(), 2u);
  const ViewerShape& mesh = scene.shapes[1][0];
  EXPECT_EQ(mesh.kind, ViewerShape::Kind::Mesh);
  EXPECT_EQ(mesh.mesh.triangles(), 4u);
  EXPECT_EQ(mesh.scale, Vector3::Constant(0.1));
  EXPECT_LT(viewerPoseError(mesh.placement,
                            Transform::FromXyzRpy(Vector3(0, 0, 0.1), Vector3(0, 0, 0.5))),
            1e-15);
  EXPECT_EQ(scene.shapes[1][1].kind, ViewerShape::Kind::Cylinder);
  EXPECT_EQ(scene.shapes[1][1].size, Vector3(0.05, 0, 0.2));
  // b's mesh is missing: a warning, and the derived inertia box. c's is
  // COLLADA: drawn (without Assimp, a warning and the box too).
  ASSERT_EQ(scene.warnings.size(), meshFormatsAvailable() ? 1u : 2u);
  EXPECT_NE(scene.warnings[0].find("vis.urdf:10: link 'b': mesh 'missing.stl' not found"),
            std::string::npos)
      << scene.warnings[0];
  std::vector<int> derived = {2};
  if (meshFormatsAvailable()) {
    ASSERT_EQ(scene.shapes[3].size(), 1u);
    EXPECT_TRUE(scene.has_visuals[3]);
    EXPECT_EQ(scene.shapes[3][0].kind, ViewerShape::Kind::Mesh);
    EXPECT_EQ(scene.shapes[3][0].mesh.triangles(), 6u);
  } else {
    EXPECT_NE(scene.warnings[1].find("link 'c': mesh 'c.dae'"), std::string::npos)
        << scene.warnings[1];
    derived.push_back(3);
  }
  for (const int body : derived) {
    EXPECT_FALSE(scene.has_visuals[static_cast<std::size_t>(body)]);
    ASSERT_EQ(scene.shapes[static_cast<std::size_t>(body)].size(), 1u);
    EXPECT_EQ(scene.shapes[static_cast<std::size_t>(body)][0].kind, ViewerShape::Kind::Box);
  }
  // The JSON carries the mesh's 36 coordinates.
  const std::string json = viewerSceneJson(scene);
  EXPECT_NE(json.find("\"kind\":\"mesh\""), std::string::npos);
  EXPECT_NE(json.find("\"vertices\":[0,0,0,0,2,0,1,0,0,"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(Viewer, TrajectoryCsvIsReadBackAndPosed) {
  const auto robot = loadUrdf(test::sharedPath("robots/ur5.urdf"));
  const Model& model = robot->model();
  Simulator sim(model, Integrator::RK4, 1e-3);
  sim.setState((VectorX(6) << 0.1, -0.5, 0.4, 0.2, -0.3, 0.6).finished(), VectorX::Zero(6));
  std::ostringstream csv;
  TrajectoryCsv writer(model, csv);
  std::vector<VectorX> qs;
  for (int k = 0; k < 20; ++k) {
    writer.write(sim);
    qs.push_back(sim.q());
    sim.step();
  }
  const std::string path = viewerTestPath("trajectory.csv");
  writeViewerTestFile(path, csv.str());
  ViewerOptions o;
  o.trajectory_path = path;
  const ViewerScene scene = buildViewerScene(model, o);
  ASSERT_EQ(scene.times.size(), 20u);
  Data data(model);
  for (std::size_t k = 0; k < qs.size(); ++k) {
    EXPECT_NEAR(scene.times[k], 1e-3 * static_cast<double>(k), 1e-12);
    // The CSV keeps 12 significant digits of q; the poses are FK's at those.
    forwardKinematics(model, data, qs[k]);
    for (std::size_t i = 0; i < data.oMi.size(); ++i)
      EXPECT_LT(viewerPoseError(scene.trajectory[k][i], data.oMi[i]), 1e-10);
  }
  std::filesystem::remove(path);
}

std::string trajectoryErrorOf(const Model& model, const std::string& text) {
  const std::string path = viewerTestPath("bad_trajectory.csv");
  writeViewerTestFile(path, text);
  std::string message = "no error";
  try {
    readTrajectoryCsv(model, path);
  } catch (const ParseError& e) {
    message = e.what();
  }
  std::filesystem::remove(path);
  return message.substr(message.find(".csv:") + 4);
}

TEST(Viewer, TrajectoryCsvErrorsNameFileLineAndColumn) {
  const auto robot = loadUrdf(test::sharedPath("robots/ur5.urdf"));
  const Model& model = robot->model();
  std::string header = "t";
  for (const char* j : {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
                        "wrist_2_joint", "wrist_3_joint"})
    header += std::string(",q_") + j;
  EXPECT_EQ(trajectoryErrorOf(model, header + ",q_bogus\n0,0,0,0,0,0,0,0\n"),
            ":1: unknown column 'q_bogus' (column 8): not t nor a q_, v_, a_ or tau_ column of "
            "model 'ur5'");
  EXPECT_EQ(trajectoryErrorOf(model, "t,q_elbow_joint\n0,1\n"),
            ":1: no column 'q_shoulder_lift_joint'");
  EXPECT_EQ(trajectoryErrorOf(model, header + "\n0,0,0,0,0,0,0\n0.1,0,0,nan,0,0,0\n"),
            ":3: column 'q_elbow_joint': 'nan' is not a finite number");
  EXPECT_EQ(trajectoryErrorOf(model, header + "\n0,0,0,0,0,0\n"), ":2: 6 cells, the header has 7");
  EXPECT_EQ(trajectoryErrorOf(model, header + "\n"), ":1: no data rows");
}

TEST(Viewer, PointCloudPlyRoundTrip) {
  const std::string path = viewerTestPath("cells.ply");
  const std::vector<Vector3> points = {{0.1, 0.2, 0.3}, {-1, 2.5, 1e-3}};
  writePointCloudPly(path, points, {1.0, 2.0}, "manipulability");
  const std::vector<Vector3> back = readPointCloudPly(path);
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_LT((back[i] - points[i]).norm(), 1e-9);
  writeViewerTestFile(path,
                      "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\n"
                      "property double y\nproperty double z\nend_header\n1 2 3\n4 5\n");
  try {
    readPointCloudPly(path);
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("cells.ply:9: vertex 1: '' is not a finite number"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove(path);
}

TEST(Viewer, WrongConfigurationSizeIsAnArgumentError) {
  const auto robot = loadUrdf(test::sharedPath("robots/ur5.urdf"));
  ViewerOptions o;
  o.q = VectorX::Zero(3);
  EXPECT_THROW(buildViewerScene(robot->model(), o), ArgumentError);
}

TEST(Viewer, PageCarriesTheSceneJson) {
  const auto robot = loadUrdf(test::sharedPath("robots/ur5.urdf"));
  const ViewerScene scene = buildViewerScene(robot->model());
  const std::string json = viewerSceneJson(scene);
  EXPECT_EQ(json.find("</"), std::string::npos);
  if (!viewerAvailable()) GTEST_SKIP() << "built without the viewer page (no node/npm)";
  const std::string html = viewerHtml(scene);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find(json), std::string::npos);
  EXPECT_NE(html.find("modynViewer"), std::string::npos);
  // Nothing to fetch: no script or style from elsewhere.
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
}

}  // namespace
}  // namespace modyn
