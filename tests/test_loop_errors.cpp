// Bad closed-loop input in YAML: loops with too few or too many dependent
// coordinates, a rod too short to close, an assembly configuration that does
// not close. Each is a ParseError at the line of the component it names (the
// rod or the joint), found here by searching the text for that component.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "modyn/modyn.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

std::string loopFileText(const std::string& relative) {
  std::ifstream f(test::sourcePath(relative));
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string loopReplaced(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

// 1-based line of the first occurrence of `needle`.
int loopLineOf(const std::string& text, const std::string& needle) {
  const size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

// Loading `text` fails at `line` with every part in the message.
void expectLoopError(const std::string& text, int line, const std::vector<std::string>& parts) {
  try {
    loadYamlString(text, {}, "loops.yaml");
    ADD_FAILURE() << "the model loaded; expected an error at line " << line;
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), "loops.yaml");
    EXPECT_EQ(e.line(), line) << e.what();
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("loops.yaml:" + std::to_string(line) + ": ", 0), 0u) << what;
    for (const std::string& p : parts) EXPECT_NE(what.find(p), std::string::npos) << what;
  }
}

const std::string kLoopSliderCrank = loopFileText("tests/data/yaml/slider_crank.yaml");
const std::string kLoopThreeRrr = loopFileText("models/three_rrr.yaml");

TEST(LoopErrors, TooManyDependentCoordinatesNamesTheOneNoLoopDetermines) {
  // The crank made dependent too: one rod, two dependent coordinates. The rod
  // takes the first on its path (the crank's); the slider's is left over.
  const std::string text =
      loopReplaced(kLoopSliderCrank, "{name: crank_joint, type: revolute, axis: y}",
                   "{name: crank_joint, type: revolute, axis: y, mode: dependent}");
  expectLoopError(text, loopLineOf(text, "{name: slider_joint"),
                  {"joint 'slider_joint' is DEPENDENT", "connecting rod 'rod'",
                   "2 dependent coordinate(s)", "1 loop constraint(s)"});
  // A dependent free-flyer platform (6 coordinates) held by three rods.
  const std::string flyer = loopReplaced(
      loopReplaced(kLoopThreeRrr,
                   "  - {name: platform_x, type: prismatic, axis: x, mode: dependent, "
                   "assembly: 0.0}\n  - {name: platform_y, type: prismatic, axis: y, mode: "
                   "dependent, assembly: 0.0}\n  - {name: platform_rz, type: revolute, axis: "
                   "z, mode: dependent, assembly: 0.0}\n",
                   "  - {name: platform_joint, type: free_flyer, mode: dependent}\n"),
      "[base, platform_x, platform_y, platform_rz, platform]", "[base, platform_joint, platform]");
  expectLoopError(
      flyer, loopLineOf(flyer, "{name: platform_joint"),
      {"joint 'platform_joint' is DEPENDENT", "6 dependent coordinate(s)", "3 loop constraint(s)"});
}

TEST(LoopErrors, TooFewDependentCoordinatesNamesTheRodLeftWithout) {
  // The 3-RRR's platform turning driven: three rods for two coordinates.
  const std::string text = loopReplaced(
      kLoopThreeRrr, "{name: platform_rz, type: revolute, axis: z, mode: dependent, assembly: 0.0}",
      "{name: platform_rz, type: revolute, axis: z}");
  expectLoopError(text, loopLineOf(text, "{name: distal3"),
                  {"connecting rod 'distal3'", "no dependent coordinate is left for its loop",
                   "2 dependent coordinate(s)", "3 loop constraint(s)"});
  // A second rod on the slider-crank's one loop.
  const std::string two = loopReplaced(
      loopReplaced(kLoopSliderCrank, "  - {name: rod, type: connecting_rod, length: 0.3}\n",
                   "  - {name: rod, type: connecting_rod, length: 0.3}\n"
                   "  - {name: rod2, type: connecting_rod, length: 0.3}\n"),
      "  - [base, guide, slider_joint, slider, rod.frame_a2]\n",
      "  - [base, guide, slider_joint, slider, rod.frame_a2]\n"
      "  - [crank.frame_b, rod2.frame_a1]\n  - [slider.frame_b, rod2.frame_a2]\n");
  expectLoopError(two, loopLineOf(two, "{name: rod2"),
                  {"connecting rod 'rod2'", "no dependent coordinate is left for its loop"});
}

TEST(LoopErrors, RodTooShortToCloseNamesTheRod) {
  // Closed form: the slider's axis 0.5 above the crank pivot, the crank 0.1
  // long: its pin is at least 0.4 from the axis, the rod is 0.3.
  const std::string offset =
      loopReplaced(kLoopSliderCrank, "{name: guide, type: fixed, placement: {xyz: [0, 0, 0]}}",
                   "{name: guide, type: fixed, placement: {xyz: [0, 0, 0.5]}}");
  expectLoopError(offset, loopLineOf(offset, "{name: rod,"),
                  {"connecting rod 'rod'", "is too short", "length 0.300000 m"});
  // Numeric: the 3-RRR's distal rods 0.05 m long. At the assembly
  // configuration the elbows are 0.505 m apart, the platform joints 0.260 m:
  // rods of 0.05 m cannot join them.
  std::string short_rods = kLoopThreeRrr;
  for (const char* rod : {"distal1", "distal2", "distal3"})
    short_rods = loopReplaced(
        short_rods, "{name: " + std::string(rod) + ", type: connecting_rod, length: 0.2",
        "{name: " + std::string(rod) + ", type: connecting_rod, length: 0.05");
  try {
    loadYamlString(short_rods, {}, "loops.yaml");
    ADD_FAILURE() << "the model loaded";
  } catch (const ParseError& e) {
    const std::string what = e.what();
    // The rod it names is one of the three, at its line.
    int named = 0;
    for (const char* rod : {"distal1", "distal2", "distal3"})
      if (what.find("connecting rod '" + std::string(rod) + "' is the farthest") !=
          std::string::npos) {
        ++named;
        EXPECT_EQ(e.line(), loopLineOf(short_rods, "{name: " + std::string(rod))) << what;
      }
    EXPECT_EQ(named, 1) << what;
    EXPECT_NE(what.find("did not close"), std::string::npos) << what;
    EXPECT_NE(what.find("its length 0.05 m"), std::string::npos) << what;
  }
}

TEST(LoopErrors, AssemblyConfigurationThatDoesNotCloseNamesTheRodAndTheValues) {
  // Closed form: the slider's axis 0.25 above the pivot; the crank's
  // assembly value (pi/2) puts the pin 0.35 from it, beyond the rod's 0.3.
  const std::string offset = loopReplaced(
      loopReplaced(kLoopSliderCrank, "{name: guide, type: fixed, placement: {xyz: [0, 0, 0]}}",
                   "{name: guide, type: fixed, placement: {xyz: [0, 0, 0.25]}}"),
      "{name: crank_joint, type: revolute, axis: y}",
      "{name: crank_joint, type: revolute, axis: y, assembly: 1.5707963267948966}");
  expectLoopError(offset, loopLineOf(offset, "{name: rod,"),
                  {"connecting rod 'rod'", "cannot close", "'crank_joint' 1.57"});
  // Without the assembly value (the crank at 0) the same loop closes.
  EXPECT_NO_THROW(loadYamlString(loopReplaced(offset, ", assembly: 1.5707963267948966}", "}")));
  // Numeric: the 3-RRR's cranks assembled at 1.2 rad put the elbows 0.808 m
  // apart; the platform joints (0.260 m apart) with rods of 0.2 m reach at
  // most 0.660 m.
  std::string wide = kLoopThreeRrr;
  for (const char* crank : {"crank1", "crank2", "crank3"})
    wide =
        loopReplaced(wide, "{name: " + std::string(crank) + ", type: revolute, axis: z,",
                     "{name: " + std::string(crank) + ", type: revolute, axis: z, assembly: 1.2,");
  try {
    loadYamlString(wide, {}, "loops.yaml");
    ADD_FAILURE() << "the model loaded";
  } catch (const ParseError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("did not close"), std::string::npos) << what;
    EXPECT_NE(what.find("'crank1' 1.2, 'crank2' 1.2, 'crank3' 1.2"), std::string::npos) << what;
    EXPECT_NE(what.find("is the farthest from closing"), std::string::npos) << what;
    EXPECT_GT(e.line(), 0) << what;
  }
}

}  // namespace
