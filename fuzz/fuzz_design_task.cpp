// libFuzzer target of the design readers: the input is read as a serial design
// task (docs/design.md#the-task-file) and as a parallel design problem
// (docs/design.md#the-problem-file); a problem that reads is evaluated at the
// middle of its ranges when its workspace has few samples, and its model
// file written. Any input either reads or throws a modyn::Error (a ParseError
// naming the line); anything else (another exception, a crash, a sanitizer
// report, a hang) is a bug.
//   cmake -DCMAKE_CXX_COMPILER=clang++ -DMODYN_BUILD_FUZZ=ON ... && ninja fuzz_design_task
//   ./fuzz/fuzz_design_task -max_total_time=120 corpus/ ../models/design
#include <cstddef>
#include <cstdint>
#include <string>

#include "modyn/design/parallel_design.hpp"
#include "modyn/design/parallel_problem.hpp"
#include "modyn/design/task.hpp"
#include "modyn/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace modyn::design;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const Task t = loadTaskString(text, "fuzz_task.yaml");
    (void)t.poses.size();
  } catch (const modyn::Error&) {
    // Rejected with a message: the expected outcome for most inputs.
  }
  try {
    const ParallelProblem p = loadParallelProblemString(text, "fuzz_problem.yaml");
    if (p.sampleCount() <= 64) {
      const StewartDesign d{(p.base_radius.lower + p.base_radius.upper) / 2,
                            (p.platform_radius.lower + p.platform_radius.upper) / 2,
                            (p.base_separation.lower + p.base_separation.upper) / 2,
                            (p.platform_separation.lower + p.platform_separation.upper) / 2, 0};
      const ParallelEvaluation e = evaluateStewart(p, workspaceSamples(p), d);
      (void)e.worst_condition;
      (void)stewartModelYaml(p, d);
    }
  } catch (const modyn::Error&) {
  }
  return 0;
}
