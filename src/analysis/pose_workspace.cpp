#include "modyn/analysis/pose_workspace.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>

#include "analysis/workspace_sampler.hpp"
#include "math/parallel_chunks.hpp"
#include "modyn/algorithms/kinematics.hpp"
#include "modyn/analysis/workspace.hpp"
#include "modyn/errors.hpp"

namespace modyn {

namespace {

using detail::SampledCoordinate;
using detail::SampleEvaluator;

// Times a cell is tried (from different neighbours) before it counts as not reached.
constexpr int kAttempts = 3;
// Cells per chunk of a search round.
constexpr std::size_t kCellChunk = 16;

// One orientation's search over the cells.
struct CellSearch {
  const Model& model;
  const VoxelGrid& grid;
  const std::vector<char>& candidate;  // cells of the position workspace
  std::vector<SampleEvaluator>& eval;
  const PoseWorkspaceOptions& o;
  int threads;
  std::size_t nc, nt;
  std::vector<std::int32_t> slot;  // per cell: its solution's entry, -1 if not reached
  std::vector<double> config, tree;
  std::size_t solves = 0;

  // A solve's outcome, kept per task until the merge.
  struct Solved {
    std::ptrdiff_t cell = -1;
    bool ok = false;
    std::vector<double> x, t;
  };

  void keep(const Solved& s, std::vector<std::int64_t>& reached) {
    if (!s.ok || slot[static_cast<std::size_t>(s.cell)] >= 0) return;
    slot[static_cast<std::size_t>(s.cell)] = static_cast<std::int32_t>(config.size() / nc);
    config.insert(config.end(), s.x.begin(), s.x.end());
    tree.insert(tree.end(), s.t.begin(), s.t.end());
    reached.push_back(s.cell);
  }

  void solveInto(SampleEvaluator& e, const double* x0, const double* t0, std::ptrdiff_t cell,
                 const Matrix3& R, Solved& s) {
    s.cell = cell;
    s.x.resize(nc);
    const std::array<int, 3> c = grid.indices(static_cast<std::size_t>(cell));
    s.ok = e.solvePose(x0, t0, Transform(R, grid.center(c[0], c[1], c[2])), o.position_tolerance,
                       o.orientation_tolerance, s.x.data());
    if (s.ok) s.t.assign(e.treeConfiguration().data(), e.treeConfiguration().data() + nt);
  }

  // Face neighbours of a cell within the grid, in a fixed order.
  int neighbours(std::ptrdiff_t c, std::ptrdiff_t out[6]) const {
    const std::array<int, 3> at = grid.indices(static_cast<std::size_t>(c));
    std::array<int, 3> d{};
    int m = 0;
    for (int f = 0; f < 6; ++f)
      if (grid.faceNeighbour(at, f, d))
        out[m++] = static_cast<std::ptrdiff_t>(grid.index(d[0], d[1], d[2]));
    return m;
  }

  void run(const Matrix3& R, const std::vector<std::vector<double>>& seeds) {
    slot.assign(grid.count.size(), -1);
    config.clear();
    tree.clear();
    std::vector<std::int64_t> frontier;
    // The seeds: each solved for its own cell's centre.
    {
      std::vector<Solved> out(seeds.size());
      auto work = [&](std::size_t s, int w) {
        SampleEvaluator& e = eval[static_cast<std::size_t>(w)];
        Vector3 p;
        e.startFromAssembly();
        if (e.evaluate(seeds[s].data(), p) != detail::SampleStatus::Reached) return;
        const std::ptrdiff_t c = grid.cellOf(p);
        if (c < 0 || candidate[static_cast<std::size_t>(c)] == 0) return;
        solveInto(e, seeds[s].data(), nullptr, c, R, out[s]);
      };
      detail::runChunks(seeds.size(), threads, work, {});
      solves += seeds.size();
      for (const Solved& s : out) keep(s, frontier);
      std::sort(frontier.begin(), frontier.end());
    }
    std::vector<std::uint8_t> attempts(grid.count.size(), 0);
    std::vector<char> listed(grid.count.size(), 0);
    while (!frontier.empty()) {
      // The unreached cells next to the last round's, each started from its
      // first reached neighbour.
      std::vector<std::int64_t> cells;
      for (std::int64_t f : frontier) {
        std::ptrdiff_t nb[6];
        const int m = neighbours(f, nb);
        for (int t = 0; t < m; ++t) {
          const auto c = static_cast<std::size_t>(nb[t]);
          if (candidate[c] == 0 || slot[c] >= 0 || attempts[c] >= kAttempts || listed[c] != 0)
            continue;
          listed[c] = 1;
          cells.push_back(nb[t]);
        }
      }
      std::sort(cells.begin(), cells.end());
      std::vector<Solved> out(cells.size());
      auto work = [&](std::size_t chunk, int w) {
        SampleEvaluator& e = eval[static_cast<std::size_t>(w)];
        for (std::size_t q = chunk * kCellChunk;
             q < std::min(cells.size(), (chunk + 1) * kCellChunk); ++q) {
          std::ptrdiff_t nb[6];
          const int m = neighbours(cells[q], nb);
          std::ptrdiff_t from = -1;
          for (int t = 0; t < m; ++t)
            if (slot[static_cast<std::size_t>(nb[t])] >= 0 && (from < 0 || nb[t] < from))
              from = nb[t];
          const auto s = static_cast<std::size_t>(slot[static_cast<std::size_t>(from)]);
          solveInto(e, &config[s * nc], nt > 0 && e.numericLoops() ? &tree[s * nt] : nullptr,
                    cells[q], R, out[q]);
        }
      };
      detail::runChunks((cells.size() + kCellChunk - 1) / kCellChunk, threads, work, {});
      solves += cells.size();
      std::vector<std::int64_t> next;
      for (std::size_t q = 0; q < cells.size(); ++q) {
        const auto c = static_cast<std::size_t>(cells[q]);
        listed[c] = 0;
        ++attempts[c];
        keep(out[q], next);
      }
      frontier.swap(next);
    }
  }
};

}  // namespace

std::vector<Matrix3> orientationCone(const Matrix3& centre, double half_angle, int count) {
  if (!(half_angle >= 0.0) || half_angle > std::numbers::pi)
    throw ArgumentError("orientation cone: the half angle must be in [0, pi] rad");
  if (count < 1) throw ArgumentError("orientation cone: at least one orientation");
  std::vector<Matrix3> out;
  out.reserve(static_cast<std::size_t>(count));
  out.push_back(centre);
  // A Fibonacci spiral over the spherical cap: even in area.
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 1; i < count; ++i) {
    const double cos_t = 1.0 - (1.0 - std::cos(half_angle)) * i / (count - 1);
    const double tilt = std::acos(std::clamp(cos_t, -1.0, 1.0));
    const double az = golden * i;
    const Vector3 axis(-std::sin(az), std::cos(az), 0.0);  // normal to z, in centre's axes
    out.emplace_back(centre * Eigen::AngleAxisd(tilt, axis).toRotationMatrix());
  }
  return out;
}

PoseWorkspaceResult poseWorkspace(const Model& model, const std::string& frame,
                                  const PoseWorkspaceOptions& options) {
  return poseWorkspace(model, model.frameId(frame), options);
}

PoseWorkspaceResult poseWorkspace(const Model& model, int frame, const PoseWorkspaceOptions& o) {
  checkFrame(model, frame, "pose workspace");
  if (o.orientations.empty()) throw ArgumentError("pose workspace: no orientation given");
  for (std::size_t k = 0; k < o.orientations.size(); ++k) {
    const Matrix3& R = o.orientations[k];
    if (!R.allFinite() || (R.transpose() * R - Matrix3::Identity()).norm() > 1e-9 ||
        R.determinant() < 0)
      throw ArgumentError("pose workspace: orientation " + std::to_string(k) +
                          " is not a rotation matrix");
  }
  if (!(o.position_tolerance > 0.0) || !(o.orientation_tolerance > 0.0))
    throw ArgumentError("pose workspace: the tolerances must be positive");
  const auto start = std::chrono::steady_clock::now();
  WorkspaceOptions wo;
  wo.samples = o.samples;
  wo.resolution = o.resolution;
  wo.seed = o.seed;
  wo.threads = o.threads;
  wo.manipulability = false;  // the cells are what is needed, not their dexterity
  const WorkspaceResult positions = sampleWorkspace(model, frame, wo);
  PoseWorkspaceResult r;
  r.dimension = positions.dimension;
  r.grid = positions.grid;
  r.cells_per_orientation.assign(o.orientations.size(), 0);
  if (positions.reached == 0 || positions.dimension < 2) {
    std::fill(r.grid.count.begin(), r.grid.count.end(), 0);
    return r;
  }
  std::vector<char> candidate(r.grid.count.size());
  for (std::size_t c = 0; c < candidate.size(); ++c) candidate[c] = r.grid.count[c] > 0 ? 1 : 0;
  std::fill(r.grid.count.begin(), r.grid.count.end(), 0);

  const std::vector<SampledCoordinate> coords = detail::sampledCoordinates(model, frame);
  const int threads = detail::threadCount(o.threads, 1u << 20);
  r.threads = threads;
  std::vector<SampleEvaluator> eval;
  eval.reserve(static_cast<std::size_t>(threads));
  for (int t = 0; t < threads; ++t) eval.emplace_back(model, frame, coords);
  // Starting points: the neutral configuration and random ones.
  std::vector<std::vector<double>> seeds;
  std::vector<double> x(coords.size());
  for (std::size_t c = 0; c < coords.size(); ++c)
    x[c] = std::clamp(0.0, coords[c].lower, coords[c].lower + coords[c].width);
  seeds.push_back(x);
  for (int s = 0; s < o.seeds; ++s) {
    eval[0].draw(o.seed ^ 0x5EEDULL, static_cast<std::uint64_t>(s), x.data());
    seeds.push_back(x);
  }
  const std::size_t nt = eval[0].numericLoops() ? static_cast<std::size_t>(model.nq_tree) : 0;
  CellSearch search{model, r.grid, candidate, eval, o, threads, coords.size(), nt, {}, {}, {}, 0};
  for (std::size_t k = 0; k < o.orientations.size(); ++k) {
    search.run(o.orientations[k], seeds);
    for (std::size_t c = 0; c < search.slot.size(); ++c)
      if (search.slot[c] >= 0) {
        ++r.grid.count[c];
        ++r.cells_per_orientation[k];
      }
  }
  r.solves = search.solves;
  const auto all = static_cast<std::uint32_t>(o.orientations.size());
  for (std::uint32_t c : r.grid.count) r.cells += c == all ? 1 : 0;
  const double m = static_cast<double>(r.cells) * std::pow(r.grid.cell, r.dimension == 2 ? 2 : 3);
  (r.dimension == 3 ? r.volume : r.area) = m;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace modyn
