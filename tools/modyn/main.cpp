// modyn: command-line front end of the library (docs/cli.md).
//   modyn info MODEL [--json]
//   modyn compute MODEL --frame NAME --states FILE.json
//   modyn ik MODEL --frame NAME --targets FILE.json [--timeout-ms T] [--seed S]
//   modyn simulate MODEL --time T [--dt DT] --out FILE.csv [--plot DIR] [--json]
//   modyn singularity MODEL --frame NAME (--q LIST | --states FILE) [--map J1,J2 --out DIR]
//   modyn assemble CATALOGUE ASSEMBLY --out MODEL.yaml|.urdf
//   modyn info ASSEMBLY.yaml [--catalog CATALOGUE] [--json]
//   modyn design CATALOGUE TASK.yaml --out DIR [--objective O] [--method enumerate|genetic]
//   modyn design-parallel PROBLEM.yaml --out DIR [--threads N] [--json]
//   modyn workspace MODEL --frame NAME [--samples N] [--resolution M] [--out DIR]
//   modyn identify MODEL --data FILE.csv [--out IDENTIFIED.yaml|.urdf] [--friction] [--consistent]
//                        [--report REPORT.json] [--json]
//   modyn identify MODEL --simulate FILE.csv [--noise TAU] [--seed S] [--duration T]
//   modyn calibrate MODEL --frame NAME --measurements FILE.csv --out CALIBRATED.yaml|.urdf
//   modyn calibrate MODEL --frame NAME --simulate DIR [--noise-position M] [--seed S]
//   modyn calibrate MODEL --frame NAME --select K --candidates FILE.csv --out CHOSEN.csv
//   modyn view MODEL [--q LIST] [--trajectory FILE.csv] [--points FILE.ply] --out FILE.html
//   modyn codegen MODEL --out DIR [--functions fk,jacobian,rnea,gravity,crba,aba] [--frame F]
// Exit status: 0 success, 1 bad model or input (message on stderr), 2 usage error.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <new>
#include <sstream>

#include "commands.hpp"
#include "modyn/errors.hpp"

#ifndef MODYN_VERSION
#define MODYN_VERSION "unknown"
#endif

namespace {

void addModelOptions(CLI::App& cmd, modyn::cli::ModelOptions& m) {
  cmd.add_option("model", m.path, "Model file: .urdf, .yaml or .yml")->required();
  cmd.add_flag("--strict-inertia", m.strict_inertia,
               "Reject non-physical inertias instead of loading them with a warning");
  cmd.add_flag("--floating-base", m.floating_base,
               "URDF only: put a free-flyer joint between the world and the root link");
}

// Commands whose output is JSON already take --json too, so that every
// command accepts it (scripts can pass it everywhere).
void addJsonAlways(CLI::App& cmd) {
  cmd.add_flag("--json")->description("Output is JSON (always, for this command); accepted too");
}

constexpr const char* kOutOfMemory =
    "modyn: error: out of memory: the input is too large for the memory available\n";

// Last resort: an allocation that fails where no exception may leave (a
// library destructor freeing a half-built JSON document allocates) ends the
// program through std::terminate. Say what happened instead of
// "terminate called after throwing an instance of 'std::bad_alloc'".
[[noreturn]] void onTerminate() {
  if (const std::exception_ptr e = std::current_exception()) {
    try {
      std::rethrow_exception(e);
    } catch (const std::bad_alloc&) {
      std::fputs(kOutOfMemory, stderr);
      std::_Exit(1);
    } catch (...) {
    }
  }
  std::fputs("modyn: internal error: the program was terminated (please report this)\n", stderr);
  std::abort();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace modyn::cli;
  std::set_terminate(onTerminate);
  CLI::App app{"modyn: robot kinematics and dynamics from URDF or modyn YAML models", "modyn"};
  app.footer(
      "Every command takes --json (machine-readable output) and --help. "
      "docs/cli.md has the reference.\nRun 'modyn COMMAND --help' for a command's options.");
  app.set_version_flag("--version", "modyn " MODYN_VERSION);
  app.require_subcommand(1);

  InfoOptions info;
  CLI::App* info_cmd = app.add_subcommand(
      "info", "Print dof, joints, bodies, frames, the tree, total mass and warnings of a model");
  addModelOptions(*info_cmd, info.model);
  info_cmd->add_flag("--json", info.json, "Print one JSON object instead of text");
  info_cmd->add_option("--catalog", info.catalogue_path,
                       "Assembly files: the module catalogue (default: the file's 'catalog' key)");

  ComputeOptions compute;
  bool pretty = false;
  CLI::App* compute_cmd = app.add_subcommand(
      "compute", "Pose and world-aligned Jacobian of a frame for each state of a JSON file");
  addModelOptions(*compute_cmd, compute.model);
  compute_cmd->add_option("--frame,-f", compute.frame, "Name of the frame")->required();
  compute_cmd
      ->add_option("--states,-s", compute.states_path,
                   "JSON file {\"joint_names\": [...], \"states\": [{\"q\": [...]}, ...]}")
      ->required();
  compute_cmd->add_flag("--pretty", pretty, "Indent the JSON output");
  addJsonAlways(*compute_cmd);

  IkCommandOptions ik;
  bool ik_pretty = false;
  CLI::App* ik_cmd = app.add_subcommand(
      "ik", "Inverse kinematics of a frame for each target pose of a JSON file (docs/ik.md)");
  addModelOptions(*ik_cmd, ik.model);
  ik_cmd->add_option("--frame,-f", ik.frame, "Name of the frame")->required();
  ik_cmd
      ->add_option("--targets", ik.targets_path,
                   "JSON file {\"targets\": [{\"pose\": [16 numbers], \"q0\": [...]}, ...]}")
      ->required();
  ik_cmd->add_option("--timeout-ms", ik.timeout_ms, "Time budget per target, ms (default 5)");
  ik_cmd->add_option("--seed", ik.seed, "Seed of the random restarts (default 42)");
  ik_cmd->add_option("--solver", ik.solver, "auto (default), numerical or analytic");
  ik_cmd->add_flag("--pretty", ik_pretty, "Indent the JSON output");
  ik_cmd->add_option("--plot", ik.plot_dir,
                     "Directory for plots of solve times and errors per target (SVG and PNG)");
  addJsonAlways(*ik_cmd);

  SimulateOptions simulate;
  CLI::App* simulate_cmd = app.add_subcommand(
      "simulate",
      "Passive (zero-torque) fixed-step simulation from an initial state, written as CSV");
  addModelOptions(*simulate_cmd, simulate.model);
  simulate_cmd->add_option("--time,-t", simulate.time, "Simulated time, s")->required();
  simulate_cmd->add_option("--dt", simulate.dt, "Time step, s (default 0.001)");
  simulate_cmd->add_option("--out,-o", simulate.out_path, "CSV file to write")->required();
  simulate_cmd->add_option("--integrator", simulate.integrator,
                           "rk4 (default) or euler (semi-implicit)");
  simulate_cmd->add_option("--q0", simulate.q0,
                           "Initial configuration, comma-separated, model order");
  simulate_cmd->add_option("--v0", simulate.v0, "Initial velocity, comma-separated, model order");
  simulate_cmd->add_option("--limits", simulate.limits,
                           "springs (default: joint limits act as stiff spring-dampers) or off");
  simulate_cmd->add_option("--limit-frequency", simulate.limit_frequency,
                           "Natural frequency of a joint on its limit spring, Hz (default 50)");
  simulate_cmd->add_option("--limit-damping-ratio", simulate.limit_damping_ratio,
                           "Damping ratio of the limit springs (default 0.2)");
  simulate_cmd->add_option("--plot", simulate.plot_dir,
                           "Directory for plots of q, v and energy over time (SVG and PNG)");
  simulate_cmd->add_flag("--json", simulate.json, "Print the run's summary as JSON");

  SingularityCommandOptions singular;
  bool singular_pretty = false;
  CLI::App* singular_cmd = app.add_subcommand(
      "singularity",
      "Singular values, condition, manipulability and singularity type of a frame (docs/cli.md)");
  addModelOptions(*singular_cmd, singular.model);
  singular_cmd->add_option("--frame,-f", singular.frame, "Name of the frame")->required();
  singular_cmd->add_option("--q", singular.q, "Configuration, comma-separated, model order");
  singular_cmd->add_option("--states,-s", singular.states_path,
                           "JSON states file, as modyn compute reads");
  singular_cmd->add_option("--space", singular.space, "full (default), position or orientation");
  singular_cmd->add_option("--length-scale", singular.length_scale,
                           "m: the angular rows times this (default 1)");
  singular_cmd->add_option("--tolerance", singular.tolerance,
                           "A distance under this is singular (default 1e-6)");
  singular_cmd->add_option("--map", singular.map,
                           "J1,J2: the serial and parallel distance over a grid of two joints");
  singular_cmd->add_option("--grid", singular.grid, "Map points per joint (default 41)");
  singular_cmd->add_option("--out,-o", singular.out_dir,
                           "Directory of the map (singularity_map.csv)");
  singular_cmd->add_flag("--pretty", singular_pretty, "Indent the JSON output");
  addJsonAlways(*singular_cmd);

  AssembleOptions assemble;
  CLI::App* assemble_cmd = app.add_subcommand(
      "assemble",
      "Generate the model of a modular robot from a module catalogue and an AIM assembly file");
  assemble_cmd->add_option("catalogue", assemble.catalogue_path, "Module catalogue (.yaml)")
      ->required();
  assemble_cmd->add_option("assembly", assemble.assembly_path, "Assembly file with the AIM (.yaml)")
      ->required();
  assemble_cmd
      ->add_option("--out,-o", assemble.out_path, "Model file to write: .yaml, .yml or .urdf")
      ->required();
  assemble_cmd->add_flag("--json", assemble.json, "Print the summary as JSON");

  // modyn design (design_command.cpp, docs/design.md).
  DesignCommandOptions design;
  CLI::App* design_cmd = app.add_subcommand(
      "design",
      "Find the best assemblies of a module inventory for a task (poses, payload, obstacles)");
  design_cmd->add_option("catalogue", design.catalogue_path, "Module catalogue (.yaml)")
      ->required();
  design_cmd->add_option("task", design.task_path, "Task file (.yaml, docs/design.md)")->required();
  design_cmd
      ->add_option("--out,-o", design.out_dir,
                   "Directory for best.yaml, best_model.yaml, ranking.json and best.svg")
      ->required();
  design_cmd->add_option("--objective", design.objective,
                         "modules, dof, mass, torque, manipulability, or a weighted sum such as "
                         "mass=1,torque=0.01 (default modules)");
  design_cmd->add_option("--max-modules", design.max_modules,
                         "Most modules, base and tool included (default: the task's limit)");
  design_cmd->add_option("--max-dof", design.max_dof,
                         "Most joint modules (default: the task's limit)");
  design_cmd->add_option("--method", design.method, "enumerate (default) or genetic");
  design_cmd->add_option("--seed", design.seed, "Seed of the genetic search (default 1)");
  design_cmd->add_option("--threads", design.threads, "Threads (default: every core)")
      ->check(CLI::NonNegativeNumber);
  design_cmd->add_option("--population", design.population,
                         "Genetic search: population (default 100)");
  design_cmd->add_option("--generations", design.generations,
                         "Genetic search: generations (default 100)");
  design_cmd->add_flag("--json", design.json, "Print ranking.json instead of the table");

  // modyn design-parallel (design_parallel_command.cpp, docs/design.md#parallel-robots).
  DesignParallelOptions design_parallel;
  CLI::App* design_parallel_cmd = app.add_subcommand(
      "design-parallel",
      "Design a Gough-Stewart platform (attachment radii and angles, leg module) for a required "
      "workspace: reachable, free of type II singularities, best worst condition number");
  design_parallel_cmd
      ->add_option("problem", design_parallel.problem_path,
                   "Problem file (.yaml, docs/design.md#parallel-robots)")
      ->required();
  design_parallel_cmd
      ->add_option("--out,-o", design_parallel.out_dir,
                   "Directory for best_model.yaml and report.json")
      ->required();
  design_parallel_cmd
      ->add_option("--threads", design_parallel.threads, "Threads (default: every core)")
      ->check(CLI::NonNegativeNumber);
  design_parallel_cmd->add_flag("--json", design_parallel.json,
                                "Print report.json instead of the summary");

  WorkspaceCommandOptions workspace;
  bool workspace_pretty = false;
  CLI::App* workspace_cmd = app.add_subcommand(
      "workspace",
      "Reachable workspace of a frame's position by joint-space sampling: volume, box, cells");
  addModelOptions(*workspace_cmd, workspace.model);
  workspace_cmd->add_option("--frame,-f", workspace.frame, "Name of the frame")->required();
  workspace_cmd->add_option("--samples,-n", workspace.samples,
                            "Joint-space samples (default 1000000)");
  workspace_cmd
      ->add_option(
          "--resolution,-r", workspace.resolution,
          "Cells along the bounding box's longest side (default 64; also counted at twice)")
      ->check(CLI::PositiveNumber);
  workspace_cmd->add_option("--seed", workspace.seed, "Seed of the samples (default 1)");
  workspace_cmd->add_option("--threads", workspace.threads, "Threads (default: every core)")
      ->check(CLI::NonNegativeNumber);
  workspace_cmd->add_option("--out,-o", workspace.out_dir,
                            "Directory for the reached cells (workspace_cells.ply) and plots");
  workspace_cmd->add_flag("--pretty", workspace_pretty, "Indent the JSON output");
  addJsonAlways(*workspace_cmd);

  // modyn identify (identify_command.cpp).
  IdentifyOptions identify;
  CLI::App* identify_cmd = app.add_subcommand(
      "identify",
      "Dynamic parameter identification from measured joint torques, or --simulate a data file");
  addModelOptions(*identify_cmd, identify.model);
  identify_cmd->add_option("--data,-d", identify.data_path,
                           "CSV: q_<joint>, v_<joint>, a_<joint>, tau_<joint> per joint, or t, "
                           "q_<joint>, tau_<joint>");
  identify_cmd->add_option("--out,-o", identify.out_path,
                           "Identified model to write (.yaml, .yml or .urdf)");
  identify_cmd->add_option("--report", identify.report_path, "JSON report to write");
  identify_cmd->add_flag("--json", identify.json, "Print the JSON report instead of text");
  identify_cmd->add_flag("--friction", identify.friction,
                         "Also identify viscous and Coulomb friction per joint");
  identify_cmd->add_flag("--rotor-inertia", identify.rotor_inertia,
                         "Also identify a rotor (reflected) inertia per joint");
  identify_cmd->add_option("--coulomb-smoothing", identify.coulomb_smoothing,
                           "Coulomb friction as tanh(v / S) instead of sign(v) (default 0: sign)");
  identify_cmd->add_flag("--consistent", identify.consistent,
                         "Physically consistent bodies (log-Cholesky) instead of least squares");
  identify_cmd->add_option("--sg-window", identify.sg_half_window,
                           "t, q, tau data: Savitzky-Golay half window, samples (default 10)");
  identify_cmd->add_option("--sg-order", identify.sg_order,
                           "t, q, tau data: Savitzky-Golay polynomial order (default 4)");
  identify_cmd->add_option("--simulate", identify.simulate_path,
                           "Write a simulated data file (optimised excitation trajectory)");
  identify_cmd->add_option("--noise", identify.noise,
                           "--simulate: torque noise standard deviation, N m (default 0)");
  identify_cmd->add_option("--seed", identify.seed, "--simulate: random seed (default 1)");
  identify_cmd->add_option("--duration", identify.duration,
                           "--simulate: s (default one period, 1 / --base-frequency)");
  identify_cmd->add_option("--rate", identify.rate, "--simulate: samples per second (default 100)");
  identify_cmd->add_option("--base-frequency", identify.base_frequency,
                           "--simulate: Fourier base frequency, Hz (default 0.1)");
  identify_cmd->add_option("--harmonics", identify.harmonics,
                           "--simulate: Fourier harmonics (default 5)");
  identify_cmd->add_option("--range", identify.range,
                           "--simulate: fraction of each joint's range used (default 0.5)");
  identify_cmd->add_option("--evaluations", identify.evaluations,
                           "--simulate: excitation optimisation budget (default 300)");
  identify_cmd->add_flag("--positions-only", identify.positions_only,
                         "--simulate: write t, q_, tau_ only");
  identify_cmd->add_option("--perturb", identify.perturb,
                           "--simulate: relative random change of the robot's inertial "
                           "parameters (default 0)");
  identify_cmd->add_option("--viscous", identify.viscous,
                           "--simulate: viscous friction added to every joint (default 0)");
  identify_cmd->add_option("--coulomb", identify.coulomb,
                           "--simulate: Coulomb friction added to every joint (default 0)");
  // modyn calibrate (calibrate_command.cpp).
  CalibrateOptions calibrate;
  CLI::App* calibrate_cmd = app.add_subcommand(
      "calibrate",
      "Kinematic calibration from measured poses or positions of a frame (CSV), or --simulate");
  addModelOptions(*calibrate_cmd, calibrate.model);
  calibrate_cmd->add_option("--frame,-f", calibrate.frame, "Name of the measured frame")
      ->required();
  calibrate_cmd->add_option("--measurements,-m", calibrate.measurements_path,
                            "CSV: one column per independent joint, x,y,z[,qx,qy,qz,qw]");
  calibrate_cmd->add_option("--out,-o", calibrate.out_path,
                            "Calibrated model to write: .yaml, .yml or .urdf");
  calibrate_cmd->add_flag("--position-only", calibrate.position_only,
                          "Use the measured positions only (also when the file has no q columns)");
  calibrate_cmd->add_option("--report", calibrate.report_path, "JSON report to write");
  calibrate_cmd->add_option("--validation", calibrate.validation_path,
                            "CSV of held-out measurements for before/after statistics");
  calibrate_cmd->add_option("--plot", calibrate.plot_path,
                            "Before/after position error plot: .svg or .png");
  calibrate_cmd->add_flag("--json", calibrate.json, "Print the report as JSON instead of a table");
  calibrate_cmd->add_option("--simulate", calibrate.simulate_dir,
                            "Write a simulated experiment to DIR instead of calibrating");
  calibrate_cmd->add_option("--count", calibrate.count,
                            "--simulate: identification measurements (default 40)");
  calibrate_cmd->add_option("--validation-count", calibrate.validation_count,
                            "--simulate: validation measurements (default 20)");
  calibrate_cmd->add_option("--noise-position", calibrate.noise_position,
                            "--simulate: position noise, m, standard deviation (default 0)");
  calibrate_cmd->add_option("--noise-orientation", calibrate.noise_orientation,
                            "--simulate: orientation noise, rad, standard deviation (default 0)");
  calibrate_cmd->add_option("--max-translation", calibrate.max_translation,
                            "--simulate: largest injected translation error, m (default 0.002)");
  calibrate_cmd->add_option("--max-rotation", calibrate.max_rotation,
                            "--simulate: largest injected rotation error, rad (default 0.5 deg)");
  calibrate_cmd->add_option("--q-range", calibrate.q_range,
                            "--simulate: LOW,HIGH for every joint (default: within the limits)");
  calibrate_cmd->add_option("--seed", calibrate.seed, "--simulate: random seed (default 1)");
  calibrate_cmd->add_option(
      "--select", calibrate.select,
      "Choose K of --candidates by the observability index O1, write to --out");
  calibrate_cmd->add_option("--candidates", calibrate.candidates_path,
                            "--select: CSV of candidate configurations (joint columns)");

  // modyn view (view_command.cpp).
  ViewCommandOptions view;
  CLI::App* view_cmd = app.add_subcommand(
      "view", "Write one self-contained HTML page that draws the model (three.js, no network)");
  addModelOptions(*view_cmd, view.model);
  view_cmd->add_option("--q", view.q, "Base configuration, comma-separated, model order");
  view_cmd->add_option("--trajectory", view.trajectory_path,
                       "CSV written by modyn simulate: played back with a time slider");
  view_cmd->add_option("--points", view.points_path,
                       "PLY point cloud (modyn workspace's workspace_cells.ply) to draw");
  view_cmd->add_option("--out,-o", view.out_path, "HTML file to write")->required();
  view_cmd->add_flag("--json", view.json,
                     "Print {out, bodies, frames, sliders, samples, points, warnings} as JSON");

  // modyn codegen (codegen_command.cpp).
  CodegenCommandOptions codegen;
  CLI::App* codegen_cmd = app.add_subcommand(
      "codegen", "Write dependency-free C99 of the model's kinematics and dynamics");
  addModelOptions(*codegen_cmd, codegen.model);
  codegen_cmd->add_option("--out,-o", codegen.out_dir, "Directory for PREFIX.h and PREFIX.c")
      ->required();
  codegen_cmd
      ->add_option("--functions", codegen.functions,
                   "Comma-separated: fk, jacobian, rnea, gravity, crba, aba, rnea_derivatives, "
                   "aba_derivatives; all (the first six, jacobian when --frame is given) or "
                   "derivatives (the last two)")
      ->capture_default_str();
  codegen_cmd->add_option("--frame,-f", codegen.frame, "The frame of the jacobian function");
  codegen_cmd->add_option(
      "--prefix", codegen.prefix,
      "C name prefix of the functions and the files (default: the model's name)");
  codegen_cmd->add_flag("--json", codegen.json,
                        "Print {header, source, functions: [{name, operations, ...}]} as JSON");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help, version or the usage error
    return code == 0 ? 0 : 2;
  }

  std::ostringstream out;
  try {
    if (info_cmd->parsed()) {
      runInfo(info, out);
    } else if (ik_cmd->parsed()) {
      ik.indent = ik_pretty ? 2 : -1;
      runIk(ik, out);
    } else if (assemble_cmd->parsed()) {
      runAssemble(assemble, out);
    } else if (design_cmd->parsed()) {
      runDesign(design, out);
    } else if (design_parallel_cmd->parsed()) {
      runDesignParallel(design_parallel, out);
    } else if (singular_cmd->parsed()) {
      singular.indent = singular_pretty ? 2 : -1;
      runSingularity(singular, out);
    } else if (simulate_cmd->parsed()) {
      runSimulate(simulate, out);
    } else if (identify_cmd->parsed()) {
      runIdentify(identify, out);
    } else if (calibrate_cmd->parsed()) {
      runCalibrate(calibrate, out);
    } else if (view_cmd->parsed()) {
      runView(view, out);
    } else if (codegen_cmd->parsed()) {
      runCodegen(codegen, out);
    } else if (workspace_cmd->parsed()) {
      workspace.indent = workspace_pretty ? 2 : -1;
      runWorkspace(workspace, out);
    } else {
      // compute streams its output (it can be hundreds of MB); it writes
      // nothing unless every state succeeds.
      compute.indent = pretty ? 2 : -1;
      runCompute(compute, std::cout);
    }
  } catch (const modyn::Error& e) {
    std::cerr << "modyn: error: " << e.what() << "\n";
    return 1;
  } catch (const InputError& e) {
    std::cerr << "modyn: error: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::fputs(kOutOfMemory, stderr);
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "modyn: error: " << e.what() << "\n";
    return 1;
  }
  std::cout << out.str() << std::flush;
  return std::cout ? 0 : 1;
}
