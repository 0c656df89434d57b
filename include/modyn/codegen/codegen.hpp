#pragma once
// Code generation: dependency-free C99 for one model, every constant of the
// model folded in, no allocation, no loop or branch on its structure (the
// recursions are unrolled over its bodies; zeros and ones of its axes,
// placements and inertias cost nothing). docs/codegen.md describes the
// functions and their argument layouts.
//
//   const GeneratedCode code = generateC(robot.model());   // rnea, crba, aba, fk
//   writeGeneratedC(code, "out");                          // out/ur5.h, out/ur5.c
//
// Trees, any joint kind, mimic couplings, drives (armature, friction), joint
// springs, and loops closed in closed form (connecting rods, with mass or
// not). Loops closed numerically and body force elements (linear springs,
// loads) are refused with an ArgumentError saying so.
#include <string>
#include <vector>

#include "modyn/compile/model.hpp"

namespace modyn {

struct CodegenOptions {
  std::string prefix;  // C identifier prefix; empty: from the model's name
  // Any of "fk", "jacobian", "rnea", "gravity", "crba", "aba",
  // "rnea_derivatives", "aba_derivatives"; "all": the first six ("jacobian"
  // only when `frame` is set); "derivatives": the last two (models without
  // quaternion coordinates).
  std::vector<std::string> functions = {"all"};
  std::string frame;  // the frame of the jacobian
};

struct GeneratedFunction {
  std::string name;                 // C name, prefix_rnea, ...
  std::string signature;            // its prototype
  std::size_t operations = 0;       // arithmetic operations in its body
  std::size_t transcendentals = 0;  // sin, cos, sqrt among them
};

struct GeneratedCode {
  std::string prefix;
  std::string header;  // <prefix>.h
  std::string source;  // <prefix>.c
  std::vector<GeneratedFunction> functions;
};

// Throws ArgumentError for a model it cannot generate (numerically closed
// loops, body force elements), an unknown function name or a prefix that is not a C identifier.
GeneratedCode generateC(const Model& model, const CodegenOptions& options = {});
// Writes DIR/<prefix>.h and DIR/<prefix>.c (creating DIR); returns their paths.
std::vector<std::string> writeGeneratedC(const GeneratedCode& code, const std::string& dir);

// "" when generateC supports the model, else why not.
std::string codegenUnsupported(const Model& model);

}  // namespace modyn
