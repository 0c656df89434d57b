#pragma once
// Reachable workspace of a frame's position, by sampling the independent
// joints that move the frame within their limits (a revolute joint without
// limits over a full turn; a prismatic joint without limits is an error asking
// for them). Closed-loop models close their loops at every sample, from the
// model's assembly configuration; samples where they cannot close, or where a
// passive (dependent) joint leaves its limits, are counted out.
//
// The reached positions are counted in cubic cells (voxels) of the bounding
// box's longest side over 2M. Random samples leave cells empty where few
// configurations reach (in a volume, many), so an expansion fills them: from
// every cell on the frontier of the reached ones, configurations near the
// cell's own are tried, until no new cell is reached. The volume (or, for a
// planar workspace, the area) is then the Richardson extrapolation
// 2 V(2M) - V(M) of the counts at 2M and M cells along the longest side, which
// removes the error of the partly filled boundary cells (proportional to the
// cell size), and |V(2M) - V(M)| is given as its uncertainty.
//
// Samples run on all cores: fixed chunks of samples, each with its own random
// stream derived from the seed, one Data per thread and the Model shared
// read-only, so that the result for a seed is the same whatever the number of
// threads.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "modyn/analysis/singularity.hpp"
#include "modyn/analysis/voxel_grid.hpp"
#include "modyn/compile/model.hpp"

namespace modyn {

struct WorkspaceOptions {
  std::size_t samples = 1'000'000;  // joint-space samples
  int resolution = 64;              // cells along the bounding box's longest side (M)
  std::uint64_t seed = 1;
  int threads = 0;  // 0: every core (std::thread::hardware_concurrency)
  // The manipulability of one configuration per fine cell (the first that
  // reached it), for the cells' colours and statistics; the measure's task
  // space (default: the frame's position, as the workspace is) and length scale.
  bool manipulability = true;
  SingularityOptions singularity{TaskSpace::Position, 1.0, 1e-6};
  // Called from the calling thread about ten times a second while the samples
  // run, with the samples done and the total (for a progress bar).
  std::function<void(std::size_t done, std::size_t total)> progress;
};

// What the samples' values are a statistic of.
struct SampleStatistics {
  std::size_t count = 0;  // the samples it is over
  double min = 0.0, max = 0.0, mean = 0.0, median = 0.0;
};

struct WorkspaceResult {
  int frame = 0;
  // 3: the positions fill a volume; 2: they lie in a plane (within 1e-9 of
  // the workspace's size), and `area` is set; 0 or 1 for a point or a line.
  int dimension = 3;
  double volume = 0.0;          // m^3 (0 unless dimension is 3)
  double area = 0.0;            // m^2, planar workspaces
  double uncertainty = 0.0;     // of the volume or area: |V(2M) - V(M)|
  double measure_coarse = 0.0;  // V(M), the cell count at resolution M times the cell size
  double measure_fine = 0.0;    // V(2M)
  // Rounds of the expansion that fills the cells the samples missed, and the
  // cells (at 2M) it filled.
  int expansion_rounds = 0;
  std::size_t expansion_cells = 0;
  std::vector<std::string> warnings;           // the measure may be low, and why
  Vector3 bounding_box_min = Vector3::Zero();  // world, m, of the reached positions
  Vector3 bounding_box_max = Vector3::Zero();
  std::size_t samples = 0;           // drawn
  std::size_t reached = 0;           // with the loops closed and every joint within limits
  std::size_t closure_failures = 0;  // the loops could not close
  std::size_t limit_violations = 0;  // a passive joint out of its limits
  double seconds = 0.0;              // wall time of the sampling
  int threads = 1;                   // used
  // Wall time of each phase, s: the samples; their cells (and the solved
  // loops of each cell's sample); the expansion; the cells' manipulability.
  struct PhaseSeconds {
    double sampling = 0.0, binning = 0.0, expansion = 0.0, manipulability = 0.0;
  } phase_seconds;
  // The reached cells at resolution M (the grid's axes: world axes, or for a
  // planar workspace its plane's; two cells of margin on every side of the
  // bounding box), each with the count of the samples and expansion
  // configurations in it.
  VoxelGrid grid;
  // Per cell of `grid`: the largest manipulability of its fine cells'
  // configurations (NaN where no cell was reached or measured), and its
  // statistics over the fine cells (manipulability option).
  std::vector<double> cell_manipulability;
  SampleStatistics manipulability;
};

// Samples the reachable positions of `frame`'s origin. Throws ArgumentError
// for an unknown frame, a frame that no joint moves, a zero sample count or
// resolution, a prismatic joint without limits, or a free-flyer or spherical
// joint moving the frame. A workspace where no sample is reached is a valid
// result with reached = 0 and zero measures.
WorkspaceResult sampleWorkspace(const Model& model, int frame,
                                const WorkspaceOptions& options = {});
WorkspaceResult sampleWorkspace(const Model& model, const std::string& frame,
                                const WorkspaceOptions& options = {});

}  // namespace modyn
