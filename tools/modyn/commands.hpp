#pragma once
// The subcommands of the `modyn` tool. Each writes its result to `out` only
// when it succeeds and throws (modyn::Error, cli::InputError) otherwise.
#include <ostream>
#include <string>

#include "cli_common.hpp"
#include "modyn/modular/model_builder.hpp"

namespace modyn::cli {

struct InfoOptions {
  ModelOptions model;
  bool json = false;
  std::string catalogue_path;  // assembly files: overrides the file's 'catalog'
};
void runInfo(const InfoOptions& options, std::ostream& out);

struct ComputeOptions {
  ModelOptions model;
  std::string frame;
  std::string states_path;
  int indent = -1;  // -1: compact JSON on one line
};
void runCompute(const ComputeOptions& options, std::ostream& out);

struct IkCommandOptions {
  ModelOptions model;
  std::string frame;
  std::string targets_path;
  double timeout_ms = 5.0;
  unsigned long long seed = 42;
  std::string solver = "auto";  // auto (closed form when the model admits one), numerical, analytic
  int indent = -1;
  std::string plot_dir;  // --plot: solve times and errors per target (SVG and PNG)
};
void runIk(const IkCommandOptions& options, std::ostream& out);  // ik_command.cpp

struct SimulateOptions {
  ModelOptions model;
  double time = 0.0;
  double dt = 1e-3;
  std::string out_path;
  std::string integrator = "rk4";
  std::string q0, v0;              // comma-separated, model order; default neutral / zero
  std::string limits = "springs";  // springs or off (JointLimitMode)
  double limit_frequency = 50.0;   // Hz (JointLimitSprings::frequency)
  double limit_damping_ratio = 0.2;
  std::string plot_dir;  // --plot: joint positions, velocities, energy (SVG and PNG)
  bool json = false;     // print the summary as one JSON object
};
void runSimulate(const SimulateOptions& options, std::ostream& out);

struct WorkspaceCommandOptions {
  ModelOptions model;
  std::string frame;
  long long samples = 1'000'000;
  int resolution = 64;
  unsigned long long seed = 1;
  int threads = 0;  // every core
  std::string out_dir;
  int indent = -1;
};
void runWorkspace(const WorkspaceCommandOptions& options,
                  std::ostream& out);  // workspace_command.cpp

struct SingularityCommandOptions {
  ModelOptions model;
  std::string frame;
  std::string q;            // comma-separated, model order
  std::string states_path;  // a states file as `modyn compute` reads
  std::string space = "full";
  double length_scale = 1.0;  // m
  double tolerance = 1e-6;
  std::string map;      // "J1,J2": a map over two joints
  int grid = 41;        // points per joint of the map
  std::string out_dir;  // the map's CSV goes there
  int indent = -1;
};
void runSingularity(const SingularityCommandOptions& options,
                    std::ostream& out);  // singularity_command.cpp

// modyn calibrate (calibrate_command.cpp): kinematic calibration from a
// measurement CSV, or (simulate_dir set) a simulated experiment written as
// the files calibration reads.
struct CalibrateOptions {
  ModelOptions model;
  std::string frame;
  std::string measurements_path, validation_path;
  std::string out_path;     // .yaml, .yml or .urdf
  std::string report_path;  // JSON
  std::string plot_path;    // .svg or .png
  bool position_only = false;
  bool json = false;
  int indent = 2;
  // --simulate DIR
  std::string simulate_dir;
  int count = 40, validation_count = 20;
  double noise_position = 0, noise_orientation = 0;  // m, rad (standard deviations)
  double max_translation = 2e-3, max_rotation = 0.5 * 3.14159265358979323846 / 180;
  std::string q_range;  // "LOW,HIGH": every joint uniform in it (default: within the limits)
  unsigned long long seed = 1;
  // --select K --candidates FILE.csv: K configurations chosen by O1, written to out_path
  int select = 0;
  std::string candidates_path;
};
void runCalibrate(const CalibrateOptions& options, std::ostream& out);

// A modular assembly read and validated (assemble_command.cpp).
struct ModularInput {
  modular::Catalogue catalogue;
  std::string catalogue_path;
  modular::AssemblySpec assembly;
  modular::KinematicGraph graph;
  modular::ComponentPlan plan;
};
// The catalogue is catalogue_path, or the assembly's 'catalog' when empty.
ModularInput loadModularInput(const std::string& assembly_path, const std::string& catalogue_path);

struct AssembleOptions {
  std::string catalogue_path;
  std::string assembly_path;
  std::string out_path;  // .yaml, .yml or .urdf
  bool json = false;     // print the summary as one JSON object
};
void runAssemble(const AssembleOptions& options, std::ostream& out);  // assemble_command.cpp

// modyn info on an assembly file: AIM, kinematic graph, POE parameters (assembly_info.cpp).
void runAssemblyInfo(const InfoOptions& options, std::ostream& out);

// modyn identify: dynamic parameter identification from a torque data file,
// or (--simulate) writing such a file from an excitation trajectory
// (identify_command.cpp).
struct IdentifyOptions {
  ModelOptions model;
  std::string data_path;
  std::string out_path;     // .urdf (the identified model)
  std::string report_path;  // JSON report
  bool friction = false;
  bool rotor_inertia = false;
  double coulomb_smoothing = 0.0;
  bool consistent = false;
  bool json = false;        // the report on stdout
  int sg_half_window = 10;  // t, q, tau data: Savitzky-Golay window and order
  int sg_order = 4;
  // --simulate FILE.csv: an excitation trajectory's q, v, a and tau.
  std::string simulate_path;
  double noise = 0.0;  // N m (N), standard deviation of the torque noise
  unsigned long long seed = 1;
  double duration = 0.0;        // s; 0: one period
  double rate = 100.0;          // samples per second
  double base_frequency = 0.1;  // Hz
  int harmonics = 5;
  double range = 0.5;           // of each joint's position range, about its middle
  int evaluations = 300;        // condition-number evaluations of the excitation optimisation
  bool positions_only = false;  // write t, q, tau only
  double perturb = 0.0;         // relative change of the simulated robot's inertial parameters
  double viscous = 0.0, coulomb = 0.0;  // friction added to the simulated robot's joints
};
void runIdentify(const IdentifyOptions& options, std::ostream& out);

// modyn design (design_command.cpp): the best assemblies of an inventory for a
// task file (docs/design.md).
struct DesignCommandOptions {
  std::string catalogue_path;
  std::string task_path;
  std::string out_dir;
  std::string objective = "modules";  // or dof, mass, torque, manipulability, "mass=1,dof=0.5"
  std::string method = "enumerate";   // or genetic
  int max_modules = 0;                // 0: the task's limit
  int max_dof = 0;
  unsigned long long seed = 1;
  int threads = 0;  // every core
  int population = 100, generations = 100;
  bool json = false;
};
void runDesign(const DesignCommandOptions& options, std::ostream& out);
// modyn design-parallel (design_parallel_command.cpp): a Gough-Stewart
// platform for a required workspace (docs/design.md#parallel-robots).
struct DesignParallelOptions {
  std::string problem_path;
  std::string out_dir;
  int threads = 0;  // every core
  bool json = false;
};
void runDesignParallel(const DesignParallelOptions& options, std::ostream& out);
// modyn view (view_command.cpp): one self-contained HTML page of the model.
struct ViewCommandOptions {
  ModelOptions model;
  std::string q;                // comma-separated, model order (default neutral)
  std::string trajectory_path;  // CSV as modyn simulate writes
  std::string points_path;      // PLY as modyn workspace writes
  std::string out_path;
  bool json = false;
};
void runView(const ViewCommandOptions& options, std::ostream& out);

struct CodegenCommandOptions {
  ModelOptions model;
  std::string out_dir;
  std::string functions = "all";  // comma-separated: fk, jacobian, rnea, gravity, crba, aba, all
  std::string prefix;             // default: from the model's name
  std::string frame;              // of the jacobian
  bool json = false;
};
void runCodegen(const CodegenCommandOptions& options, std::ostream& out);  // codegen_command.cpp

}  // namespace modyn::cli
