// Every error of catalogue and assembly files, and every AIM validation error,
// with its message and line.
#include <gtest/gtest.h>

#include <filesystem>

#include "modyn/modular/model_builder.hpp"
#include "modyn/modyn.hpp"

using namespace modyn;
using namespace modyn::modular;

namespace {

const char* kCatalogue = R"(name: kit
modules:
  B: {type: base, ports: [{}]}
  R: {type: revolute, axis: z, input: {rpy: [3.141592653589793, 0, 0]}, output: {xyz: [0, 0, 0.1]}}
  L2: {type: link, mass: 1, inertia: {ixx: 0.01, iyy: 0.01, izz: 0.01},
       ports: [{rpy: [3.141592653589793, 0, 0]}, {xyz: [0.3, 0, 0]}]}
  Y3: {type: link, mass: 1, inertia: {ixx: 0.01, iyy: 0.01, izz: 0.01},
       ports: [{rpy: [3.141592653589793, 0, 0]}, {xyz: [0.1, 0, 0]}, {xyz: [-0.1, 0, 0]}]}
  E: {type: end_effector, ports: [{}], tool: {xyz: [0, 0, 0.1]}}
)";

// Lines:  1 name, 2 base, 3 links:, 4-6 b, l1, l2, 7 joints:, 8-9 j1, j2, 10 aim:, 11-13 rows.
std::string assembly(const std::string& rows = "  - [1, 0]\n  - [1, 2]\n  - [0, 1]\n",
                     const std::string& l2_module = "L2",
                     const std::string& j2 = "{name: j2, module: R}",
                     const std::string& base = "b") {
  return "name: t\nbase: " + base +
         "\nlinks:\n  - {name: b, module: B}\n  - {name: l1, module: L2}\n" +
         "  - {name: l2, module: " + l2_module + "}\njoints:\n  - {name: j1, module: R}\n  - " +
         j2 + "\naim:\n" + rows;
}

struct Failure {
  std::string message;
  int line = -1;
};

// The ParseError of reading, validating and building `text` against kCatalogue.
Failure failure(const std::string& text, const std::string& catalogue = kCatalogue) {
  try {
    const Catalogue cat = loadCatalogueString(catalogue, "kit.yaml");
    assemble(cat, loadAssemblyString(text, "t.yaml"));
  } catch (const ParseError& e) {
    return {e.what(), e.line()};
  } catch (const std::exception& e) {
    return {std::string("not a ParseError: ") + e.what(), -2};
  }
  return {"no error", -3};
}

Failure catalogueFailure(const std::string& text) {
  try {
    loadCatalogueString(text, "kit.yaml");
  } catch (const ParseError& e) {
    return {e.what(), e.line()};
  } catch (const std::exception& e) {
    return {std::string("not a ParseError: ") + e.what(), -2};
  }
  return {"no error", -3};
}

}  // namespace

TEST(ModularErrors, TheBaseCaseIsValid) {
  EXPECT_EQ(failure(assembly()).message, "no error");
  auto robot = assemble(loadCatalogueString(kCatalogue), loadAssemblyString(assembly()));
  EXPECT_EQ(robot->model().nv, 2);
}

TEST(ModularErrors, JointAttachedToOneLink) {
  const Failure f = failure(assembly("  - [1, 0]\n  - [1, 2]\n  - [0, 0]\n"));
  EXPECT_EQ(f.message,
            "t.yaml:9: joint module 'j2' (column 2) is attached to 1 link module (link module "
            "'l1' (row 2)); a "
            "joint module connects exactly two link modules, so its column has exactly two "
            "non-zero entries");
  EXPECT_EQ(f.line, 9);
}

TEST(ModularErrors, JointAttachedToThreeLinks) {
  const Failure f = failure(assembly("  - [1, 0]\n  - [1, 2]\n  - [2, 1]\n"));
  EXPECT_EQ(f.message,
            "t.yaml:8: joint module 'j1' (column 1) is attached to 3 link modules (link module 'b' "
            "(row 1), link "
            "module 'l1' (row 2), link module 'l2' (row 3)); a joint module connects exactly two "
            "link modules, so "
            "its column has exactly two non-zero entries");
}

TEST(ModularErrors, JointAttachedToNothing) {
  const Failure f = failure(assembly("  - [1, 0]\n  - [1, 0]\n  - [0, 0]\n"));
  EXPECT_EQ(f.message,
            "t.yaml:9: joint module 'j2' (column 2) is attached to 0 link modules (no link "
            "module); a joint module "
            "connects exactly two link modules, so its column has exactly two non-zero entries");
}

TEST(ModularErrors, JointOutputOnBothLinks) {
  EXPECT_EQ(failure(assembly("  - [1, 0]\n  - [1, -2]\n  - [0, 1]\n")).message, "no error");
  EXPECT_EQ(failure(assembly("  - [1, 0]\n  - [1, -2]\n  - [0, -1]\n")).message,
            "t.yaml:9: joint module 'j2' (column 2) has its output on both link modules (link "
            "module 'l1' (row 2) and link module 'l2' (row 3) have negative entries); at most one "
            "entry of a column is negative, the link module holding the joint's output");
  // A negative port is checked against the module's ports like a positive one.
  EXPECT_EQ(failure(assembly("  - [1, 0]\n  - [1, -3]\n  - [0, 1]\n")).message,
            "t.yaml:12: AIM entry (link module 'l1' (row 2), joint module 'j2' (column 2)) is port "
            "3, but module 'L2' has 2 ports (1 to 2)");
  EXPECT_EQ(failure(assembly("  - [1, 0]\n  - [-1, -1]\n  - [0, 1]\n")).message.substr(0, 50),
            "t.yaml:12: port 1 of link module 'l1' (row 2) is u");
}

TEST(ModularErrors, PortUsedTwice) {
  const Failure f = failure(assembly("  - [1, 0]\n  - [1, 1]\n  - [0, 1]\n"));
  EXPECT_EQ(f.message,
            "t.yaml:12: port 1 of link module 'l1' (row 2) is used twice: by joint module 'j1' "
            "(column 1) and by "
            "joint module 'j2' (column 2); a port takes one joint module");
  EXPECT_EQ(f.line, 12);
}

TEST(ModularErrors, PortTheModuleDoesNotHave) {
  Failure f = failure(assembly("  - [1, 0]\n  - [1, 3]\n  - [0, 1]\n"));
  EXPECT_EQ(f.message,
            "t.yaml:12: AIM entry (link module 'l1' (row 2), joint module 'j2' (column 2)) is port "
            "3, but module "
            "'L2' has 2 ports (1 to 2)");
  f = failure(assembly("  - [2, 0]\n  - [1, 2]\n  - [0, 1]\n"));
  EXPECT_EQ(f.message,
            "t.yaml:11: AIM entry (link module 'b' (row 1), joint module 'j1' (column 1)) is port "
            "2, but module 'B' "
            "has 1 port (1)");
}

TEST(ModularErrors, DisconnectedAssembly) {
  // b -j1- l1 and, apart, l2 -j2- l3.
  const std::string text =
      "base: b\nlinks:\n  - {name: b, module: B}\n  - {name: l1, module: L2}\n  - {name: l2, "
      "module: L2}\n"
      "  - {name: l3, module: E}\njoints:\n  - {name: j1, module: R}\n  - {name: j2, module: R}\n"
      "aim:\n  - [1, 0]\n  - [1, 0]\n  - [0, 2]\n  - [0, 1]\n";
  const Failure f = failure(text);
  EXPECT_EQ(f.message,
            "t.yaml:5: link module 'l2' (row 3) is not connected to the base 'b' through joint "
            "modules; attach it "
            "(AIM entries) or remove it");
  EXPECT_EQ(f.line, 5);
}

TEST(ModularErrors, CycleWithoutDependentJoints) {
  // b -j1- l1, and l1 -j2- l2 -j3- l1: two joints between the same links
  // (tests/test_modular_cycles.cpp has the loops that close).
  const std::string text =
      "base: b\nlinks:\n  - {name: b, module: B}\n  - {name: l1, module: Y3}\n  - {name: l2, "
      "module: L2}\n"
      "joints:\n  - {name: j1, module: R}\n  - {name: j2, module: R}\n  - {name: j3, module: R}\n"
      "aim:\n  - [1, 0, 0]\n  - [1, 2, 3]\n  - [0, 1, 2]\n";
  const Failure f = failure(text);
  EXPECT_EQ(f.message,
            "t.yaml:9: the assembly has a cycle: l1 -j2- l2 -j3- l1, and none of its joint "
            "modules is dependent; a closed loop is solved for its dependent joints: give the "
            "joint modules of the loop that are not actuated 'mode: dependent' in 'joints' (the "
            "loop is cut rigidly at joint module 'j3' (column 3); it needs as many dependent "
            "coordinates as the cut has independent constraints: 6 for a spatial loop, 3 for a "
            "planar one)");
  // A longer cycle through the base's subtree: b -j1- l1 -j2- l2 -j3- l3 -j4- l1.
  const std::string longer =
      "base: b\nlinks:\n  - {name: b, module: B}\n  - {name: l1, module: Y3}\n  - {name: l2, "
      "module: L2}\n"
      "  - {name: l3, module: L2}\njoints:\n  - {name: j1, module: R}\n  - {name: j2, module: R}\n"
      "  - {name: j3, module: R}\n  - {name: j4, module: R}\n"
      "aim:\n  - [1, 0, 0, 0]\n  - [1, 2, 0, 3]\n  - [0, 1, 2, 0]\n  - [0, 0, 1, 2]\n";
  EXPECT_EQ(failure(longer).message,
            "t.yaml:11: the assembly has a cycle: l1 -j2- l2 -j3- l3 -j4- l1, and none of its "
            "joint modules is dependent; a closed loop is solved for its dependent joints: give "
            "the joint modules of the loop that are not actuated 'mode: dependent' in 'joints' "
            "(the loop is cut rigidly at joint module 'j4' (column 4); it needs as many "
            "dependent coordinates as the cut has independent constraints: 6 for a spatial "
            "loop, 3 for a planar one)");
}

TEST(ModularErrors, UnknownModuleNames) {
  Failure f = failure(assembly("  - [1, 0]\n  - [1, 2]\n  - [0, 1]\n", "L3"));
  EXPECT_EQ(f.message,
            "t.yaml:6: link module 'l2' (row 3) has unknown module 'L3'; did you mean 'L2'? link "
            "modules of "
            "catalogue 'kit': B, L2, Y3, E");
  EXPECT_EQ(f.line, 6);
  f = failure(assembly("  - [1, 0]\n  - [1, 2]\n  - [0, 1]\n", "L2", "{name: j2, module: RR}"));
  EXPECT_EQ(f.message,
            "t.yaml:9: joint module 'j2' (column 2) has unknown module 'RR'; did you mean 'R'? "
            "joint modules of "
            "catalogue 'kit': R");
}

TEST(ModularErrors, ModulesOfTheWrongKind) {
  EXPECT_EQ(failure(assembly("  - [1, 0]\n  - [1, 2]\n  - [0, 1]\n", "R")).message,
            "t.yaml:6: link module 'l2' (row 3) is of module 'R', a joint module; rows are link "
            "modules (B, L2, Y3, "
            "E)");
  EXPECT_EQ(
      failure(assembly("  - [1, 0]\n  - [1, 2]\n  - [0, 1]\n", "L2", "{name: j2, module: L2}"))
          .message,
      "t.yaml:9: joint module 'j2' (column 2) is of module 'L2', a link module; columns are joint "
      "modules (R)");
  EXPECT_EQ(failure(assembly("  - [1, 0]\n  - [1, 2]\n  - [0, 1]\n", "B")).message,
            "t.yaml:6: link module 'l2' (row 3) is of module 'B', a base module, but the base is "
            "'b'; an assembly "
            "has one base");
  EXPECT_EQ(
      failure(assembly("  - [0, 1]\n  - [1, 2]\n  - [1, 0]\n", "L2", "{name: j2, module: R}", "l2"))
          .message,
      "t.yaml:6: the base link module 'l2' (row 3) is of module 'L2', a link module; the base row "
      "needs a "
      "module of type base");
}

TEST(ModularErrors, MalformedAssemblyFiles) {
  EXPECT_EQ(failure(assembly("  - [1, 0]\n  - [1, 2]\n")).message,
            "t.yaml:11: 'aim' must be a list of 3 rows, one per link module (b, l1, l2), got a "
            "list of 2 items");
  EXPECT_EQ(failure(assembly("  - [1, 0]\n  - [1, 2, 0]\n  - [0, 1]\n")).message,
            "t.yaml:12: 'aim' row 2 (link module 'l1') must be a list of 2 port numbers, one per "
            "joint module (j1, "
            "j2), got a list of 3 items");
  // Entry (2, 2): row 2 is on line 12.
  const std::string entry22 =
      "t.yaml:12: 'aim' row 2 (link module 'l1') entry 2 (joint module 'j2')";
  const std::string must_be = entry22 +
                              " must be a port number p (or -p: the joint module's output on port "
                              "p, or [p, degrees]: turned about the "
                              "port axis), or 0 (not attached), got ";
  EXPECT_EQ(failure(assembly("  - [1, 0]\n  - [1, x]\n  - [0, 1]\n")).message, must_be + "'x'");
  EXPECT_EQ(failure(assembly("  - [1, 0]\n  - [1, 1.5]\n  - [0, 1]\n")).message, must_be + "'1.5'");
  // Turned attachments: [port, degrees].
  EXPECT_EQ(failure(assembly("  - [1, 0]\n  - [1, [x, 90]]\n  - [0, 1]\n")).message,
            must_be + "'x'");
  EXPECT_EQ(failure(assembly("  - [1, 0]\n  - [1, [2]]\n  - [0, 1]\n")).message,
            entry22 + ": a turned attachment is [port, degrees], got a list of 1 item");
  EXPECT_EQ(failure(assembly("  - [1, 0]\n  - [1, [2, 90, 0]]\n  - [0, 1]\n")).message,
            entry22 + ": a turned attachment is [port, degrees], got a list of 3 items");
  EXPECT_EQ(failure(assembly("  - [1, [0, 90]]\n  - [1, 2]\n  - [0, 1]\n")).message,
            "t.yaml:11: 'aim' row 1 (link module 'b') entry 2 (joint module 'j2') turns an "
            "attachment that is not there (port 0); a turn needs a port");
  EXPECT_EQ(failure(assembly("  - [1, 0]\n  - [1, [2, quarter]]\n  - [0, 1]\n")).message,
            entry22 + ": the turn must be a finite number of degrees, got 'quarter'");
  EXPECT_EQ(failure(assembly("  - [1, 0]\n  - [1, [2, .nan]]\n  - [0, 1]\n")).message,
            entry22 + ": the turn must be a finite number of degrees, got '.nan'");
  EXPECT_EQ(
      failure(assembly("  - [[1, 180], 0]\n  - [[1, -90], [2, 30]]\n  - [0, [1, 45.5]]\n")).message,
      "no error");
  EXPECT_EQ(
      failure(assembly("  - [1, 0]\n  - [1, -2147483648]\n  - [0, 1]\n")).message.substr(0, 47),
      "t.yaml:12: 'aim' row 2 (link module 'l1') entry");
  EXPECT_EQ(failure(assembly("  - [1, 0]\n  - [1, 2]\n  - [0, 1]\n", "L2", "{name: l1, module: R}"))
                .message,
            "t.yaml:9: duplicate module instance name 'l1' (first defined at line 5)");
  EXPECT_EQ(
      failure(assembly("  - [1, 0]\n  - [1, 2]\n  - [0, 1]\n", "L2", "{name: j2, module: R}", "bb"))
          .message,
      "t.yaml:2: the base 'bb' is not one of the link modules (rows); did you mean 'b'? rows: b, "
      "l1, l2");
  EXPECT_EQ(failure(assembly() + "extra: 1\n").message,
            "t.yaml:14: unknown key 'extra' in the assembly; valid keys: name, catalog, base, "
            "links, joints, aim");
  EXPECT_EQ(failure("base: b\nlinks: [{name: b, module: B}]\njoints: []\naim: [[]]\n").message,
            "t.yaml:3: assembly 'joints' must be a non-empty list of {name: .., module: ..}, got a "
            "list of 0 items");
  EXPECT_EQ(failure("base: b\nlinks: [{name: b.x, module: B}]\n").message.substr(0, 46),
            "t.yaml:2: assembly 'links' entry 'name' 'b.x' ");
  EXPECT_EQ(failure("aim: [1, 2\n").message.substr(0, 21), "t.yaml:2: YAML error:");
  EXPECT_EQ(failure(assembly()).message, "no error");
}

TEST(ModularErrors, GeneratedNamesMustNotCollide) {
  const Failure f = failure(
      assembly("  - [1, 0]\n  - [1, 2]\n  - [0, 1]\n", "L2", "{name: l2_mount, module: R}"));
  EXPECT_EQ(f.message,
            "t.yaml:6: the model generated from the assembly needs a component named 'l2_mount', "
            "which the module "
            "instance at line 9 also names; rename one of them ('world' and the suffixes _mount, "
            "_housing, _output "
            "are used by the generated components)");
}

TEST(ModularErrors, CatalogueErrors) {
  EXPECT_EQ(catalogueFailure("modules:\n  A: {type: revolut, axis: z}\n").message,
            "kit.yaml:2: module 'A' has unknown type 'revolut'; did you mean 'revolute'? valid "
            "types: base, link, "
            "end_effector, revolute, prismatic");
  EXPECT_EQ(catalogueFailure("modules:\n  A: {type: revolute, input: {}, output: {}}\n").message,
            "kit.yaml:2: module 'A': missing required key 'axis'");
  EXPECT_EQ(
      catalogueFailure("modules:\n  A: {type: revolute, axis: w, input: {}, output: {}}\n").message,
      "kit.yaml:2: module 'A' 'axis' must be one of x, y, z, -x, -y, -z or a list [x, y, z], got "
      "'w'");
  EXPECT_EQ(catalogueFailure("modules:\n  A: {type: link, ports: [{}], mas: 1}\n").message,
            "kit.yaml:2: unknown key 'mas' in module 'A'; did you mean 'mass'? valid keys: type, "
            "mass, com, inertia, "
            "ports");
  EXPECT_EQ(catalogueFailure("modules:\n  A: {type: link, ports: []}\n").message,
            "kit.yaml:2: module 'A' 'ports' must be a non-empty list of placements (port 1, port "
            "2, ...), got a "
            "list of 0 items");
  EXPECT_EQ(
      catalogueFailure("modules:\n  A: {type: end_effector, ports: [{}, {}], tool: {}}\n").message,
      "kit.yaml:2: module 'A': an end effector has exactly one port, got a list of 2 items");
  EXPECT_EQ(catalogueFailure(
                "modules:\n  A: {type: link, ports: [{}], mass: 1,\n     inertia: {ixx: 1, iyy: 1, "
                "izz: 3}}\n")
                .message,
            "kit.yaml:3: module 'A': principal moments 1, 1, 3 break the triangle inequality (3 > "
            "1 + 1)");
  EXPECT_EQ(
      catalogueFailure(
          "modules:\n  A: {type: revolute, axis: z, input: {}, output: {}, gear: {ratio: 0}}\n")
          .message,
      "kit.yaml:2: module 'A' 'gear' 'ratio' must be non-zero");
  EXPECT_EQ(
      catalogueFailure("modules:\n  A: {type: link, ports: [{}]}\n  A: {type: link, ports: [{}]}\n")
          .message,
      "kit.yaml:3: duplicate key 'A' in catalogue 'modules' (first given at line 2)");
  EXPECT_EQ(catalogueFailure("modules: {}\n").message,
            "kit.yaml:1: catalogue 'modules' is empty; define at least one module");
  EXPECT_EQ(catalogueFailure(kCatalogue).message, "no error");
}

// The value rules the model format uses too (src/io/yaml_values.cpp; the model
// side is tested in tests/test_yaml_model.cpp, YamlErrors.ValueRules).
TEST(ModularErrors, SharedValueRules) {
  const std::string joint = "modules:\n  A: {type: revolute, input: {}, output: {}, ";
  // A zero axis: not longer than 1e-9 (the catalogue allowed down to 1e-12).
  EXPECT_EQ(catalogueFailure(joint + "axis: [1e-10, 0, 0]}\n").message,
            "kit.yaml:2: module 'A' 'axis' has zero length; give a non-zero direction");
  EXPECT_EQ(catalogueFailure(joint + "axis: [1e-8, 0, 0]}\n").message, "no error");
  EXPECT_EQ(catalogueFailure(joint + "axis: z, gear: {ratio: 2, coulomb: -1}}\n").message,
            "kit.yaml:2: module 'A' 'gear' 'coulomb' must be >= 0, got '-1'");
  EXPECT_EQ(catalogueFailure(joint + "axis: z, limits: {lower: 1, upper: -1}}\n").message,
            "kit.yaml:2: module 'A' 'limits': lower limit '1' is above upper limit '-1'");
  EXPECT_EQ(catalogueFailure(joint + "axis: z, limits: {velocity: -1}}\n").message,
            "kit.yaml:2: module 'A' 'limits' 'velocity' must be >= 0, got '-1'");
  EXPECT_EQ(catalogueFailure("modules:\n  A: {type: link, ports: [{}], mass: -2}\n").message,
            "kit.yaml:2: module 'A' 'mass' must be >= 0 kg, got '-2'");
  EXPECT_EQ(catalogueFailure(joint + "axis: z, housing: {mass: -2}}\n").message,
            "kit.yaml:2: module 'A' 'housing' 'mass' must be >= 0 kg, got '-2'");
  // Quoted numbers are text.
  EXPECT_EQ(
      catalogueFailure("modules:\n  A: {type: link, ports: [{}], mass: \"1\"}\n").message,
      "kit.yaml:2: module 'A' 'mass' must be a number, got the quoted text '1'; write numbers "
      "without quotes");
  EXPECT_EQ(
      catalogueFailure(joint + "axis: z, gear: {ratio: '50'}}\n").message,
      "kit.yaml:2: module 'A' 'gear' 'ratio' must be a number, got the quoted text '50'; write "
      "numbers without quotes");
  EXPECT_EQ(failure(assembly("  - [1, 0]\n  - [\"1\", 2]\n  - [0, 1]\n")).message.substr(0, 47),
            "t.yaml:12: 'aim' row 2 (link module 'l1') entry");
  EXPECT_EQ(failure(assembly("  - [1, 0]\n  - [1, 2]\n  - [0, [1, '90']]\n")).message.substr(0, 10),
            "t.yaml:13:");
}

TEST(ModularErrors, FileReadingErrors) {
  try {
    loadCatalogue("/nonexistent/kit.yaml");
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/nonexistent/kit.yaml: cannot open the file: it does not exist");
  }
  const std::string dir =
      (std::filesystem::temp_directory_path() / "modyn_test_modular_dir").string();
  std::filesystem::create_directories(dir);
  try {
    loadAssembly(dir);
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()),
              dir + ": is a directory; give the path of a model file inside it");
  }
  std::filesystem::remove(dir);
}
