#include "modyn/analysis/workspace.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include "analysis/large_pages.hpp"
#include "analysis/workspace_sampler.hpp"
#include "math/parallel_chunks.hpp"
#include "modyn/algorithms/configuration.hpp"
#include "modyn/algorithms/kinematics.hpp"
#include "modyn/errors.hpp"

namespace modyn {

namespace {

using detail::LargeVector;
using detail::SampledCoordinate;
using detail::SampleEvaluator;
using detail::SampleStatus;

// Samples per chunk of work (the threads take chunks in turn).
constexpr std::size_t kChunk = 4096;
// Frontier cells per chunk of an expansion round.
constexpr std::size_t kFrontierChunk = 64;
// Configurations tried from each frontier cell in a round: a Jacobian step
// towards each of its (up to six) face neighbours, then random perturbations.
constexpr int kTries = 12;
// Rounds of expansion at most (each moves the frontier by a cell or two).
constexpr int kMaxRounds = 1000;
// Coarse cells of margin around the sampled positions' box, on each side,
// that the expansion may fill.
constexpr int kMargin = 2;

// Grid axes for the positions: world axes for a volume; for a planar set its
// plane's axes (a world plane's when the plane is one, else the principal
// axes), the normal last. Sets dimension (the count of principal extents
// above 1e-9 of the largest).
Matrix3 gridAxes(const LargeVector<Vector3>& p, const LargeVector<SampleStatus>& status,
                 std::size_t reached, int& dimension, int threads) {
  // Sums per chunk, added in chunk order: the same whatever the thread count.
  // (Each summed in a local and stored once: neighbouring chunks' sums share
  // cache lines, which two threads adding into them would pass back and forth.)
  const std::size_t chunks = (p.size() + kChunk - 1) / kChunk;
  std::vector<Vector3> sums(chunks, Vector3::Zero());
  std::vector<Matrix3> squares(chunks, Matrix3::Zero());
  detail::runChunks(chunks, threads,
                    [&](std::size_t c, int) {
                      Vector3 sum = Vector3::Zero();
                      for (std::size_t i = c * kChunk; i < std::min(p.size(), (c + 1) * kChunk);
                           ++i)
                        if (status[i] == SampleStatus::Reached) sum += p[i];
                      sums[c] = sum;
                    },
                    {});
  Vector3 mean = Vector3::Zero();
  for (const Vector3& v : sums) mean += v;
  mean /= static_cast<double>(reached);
  detail::runChunks(chunks, threads,
                    [&](std::size_t c, int) {
                      Matrix3 square = Matrix3::Zero();
                      for (std::size_t i = c * kChunk; i < std::min(p.size(), (c + 1) * kChunk);
                           ++i)
                        if (status[i] == SampleStatus::Reached)
                          square.noalias() += (p[i] - mean) * (p[i] - mean).transpose();
                      squares[c] = square;
                    },
                    {});
  Matrix3 cov = Matrix3::Zero();
  for (const Matrix3& m : squares) cov += m;
  const Eigen::SelfAdjointEigenSolver<Matrix3> eig(cov / static_cast<double>(reached));
  const Vector3 ext = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();  // ascending
  const double tol = 1e-9 * std::max(ext(2), 1e-300);
  dimension = (ext(0) > tol ? 1 : 0) + (ext(1) > tol ? 1 : 0) + (ext(2) > tol ? 1 : 0);
  if (dimension != 2) return Matrix3::Identity();
  const Vector3 n = eig.eigenvectors().col(0);
  int k = 0;
  n.cwiseAbs().maxCoeff(&k);
  Matrix3 a;
  if (std::abs(std::abs(n(k)) - 1.0) <
      1e-9) {  // a world plane: its two world axes, then its normal
    const int u = k == 0 ? 1 : 0, v = k == 2 ? 1 : 2;
    a << Matrix3::Identity().col(u), Matrix3::Identity().col(v), Matrix3::Identity().col(k);
  } else {
    a << eig.eigenvectors().col(2), eig.eigenvectors().col(1), n;
  }
  if (a.determinant() < 0) a.col(2) = -a.col(2);
  return a;
}

// A fine grid of cell h = (longest side) / (2 M) around the reached positions,
// with a margin, its cell counts in pairs so that each coarse cell (2 h) is
// 2 x 2 (x 2) fine ones.
VoxelGrid fineGrid(const LargeVector<Vector3>& p, const LargeVector<SampleStatus>& status,
                   const Matrix3& axes, int dimension, int resolution, int threads) {
  // The reached positions' box in the grid's axes, per chunk (min and max:
  // the same whatever the thread count).
  const std::size_t chunks = (p.size() + kChunk - 1) / kChunk;
  const Vector3 inf = Vector3::Constant(std::numeric_limits<double>::infinity());
  std::vector<Vector3> chunk_lo(chunks, inf), chunk_hi(chunks, -inf);
  detail::runChunks(chunks, threads,
                    [&](std::size_t c, int) {
                      Vector3 l = inf, h = -inf;
                      for (std::size_t i = c * kChunk; i < std::min(p.size(), (c + 1) * kChunk);
                           ++i)
                        if (status[i] == SampleStatus::Reached) {
                          const Vector3 x = axes.transpose() * p[i];
                          l = l.cwiseMin(x);
                          h = h.cwiseMax(x);
                        }
                      chunk_lo[c] = l;
                      chunk_hi[c] = h;
                    },
                    {});
  Vector3 lo = inf, hi = -inf;
  for (std::size_t c = 0; c < chunks; ++c) {
    lo = lo.cwiseMin(chunk_lo[c]);
    hi = hi.cwiseMax(chunk_hi[c]);
  }
  const Vector3 ext = hi - lo;
  const int used = dimension == 2 ? 2 : 3;
  const double longest = ext.head(used).maxCoeff();
  // A curve or a line: cells as if its extent were the longest side.
  const double coarse = (longest > 0.0 ? longest : 1.0) / resolution;
  int n[3] = {1, 1, 1};
  Vector3 origin = lo;
  for (int a = 0; a < used; ++a) {
    const int cells = std::max(1, static_cast<int>(std::ceil(ext(a) / coarse - 1e-9)));
    n[a] = 2 * (cells + 2 * kMargin);
    origin(a) -= kMargin * coarse;
  }
  // A planar grid's one layer of cells is centred on the plane.
  if (dimension == 2) origin.z() -= 0.25 * coarse;
  return VoxelGrid(axes * origin, axes, 0.5 * coarse, n[0], n[1], n[2]);
}

// The coarse grid: each cell the sum of its 2 x 2 (x 2) fine cells.
VoxelGrid coarseGrid(const VoxelGrid& fine, int dimension) {
  const int nz = dimension == 2 ? 1 : fine.nz / 2;
  VoxelGrid g(fine.origin, fine.axes, 2.0 * fine.cell, fine.nx / 2, fine.ny / 2, nz);
  if (dimension == 2) g.origin -= fine.axes.col(2) * (0.5 * fine.cell);
  for (int k = 0; k < fine.nz; ++k)
    for (int j = 0; j < fine.ny; ++j)
      for (int i = 0; i < fine.nx; ++i)
        g.count[g.index(i / 2, j / 2, dimension == 2 ? 0 : k / 2)] +=
            fine.count[fine.index(i, j, k)];
  return g;
}

double cellMeasure(const VoxelGrid& g, int dimension) {
  return static_cast<double>(g.reachedCells()) * std::pow(g.cell, dimension == 2 ? 2 : 3);
}

// Fills the cells that the samples missed: from each cell on the reached
// cells' frontier, configurations near its own (a step that moves the frame by
// up to about two fine cells) are tried, and the cells they reach join the
// frontier of the next round, until a round reaches no new cell.
struct Expansion {
  const Model& model;
  const std::vector<SampledCoordinate>& coords;
  std::vector<SampleEvaluator>& eval;
  const WorkspaceOptions& options;
  VoxelGrid& grid;
  LargeVector<double>& config;      // per reached cell: a configuration that reaches it
  LargeVector<std::int32_t>& slot;  // per cell: its entry in config, -1 if unreached
  LargeVector<double>& tree;  // numeric loops: per reached cell, the solved tree configuration
  Vector3& lo;
  Vector3& hi;
  int rounds = 0;
  std::size_t added = 0;
  std::size_t escaped = 0;  // reached positions beyond the grid's margin

  void run(int threads) {
    const std::size_t nc = coords.size();
    // The step: revolute joints turn by up to 2 h / reach, prismatic ones
    // slide by up to 2 h.
    const double reach = std::max((hi - lo).norm(), 1e-9);
    std::vector<double> step(nc);
    for (std::size_t c = 0; c < nc; ++c)
      step[c] = (coords[c].angular ? 2.0 / reach : 2.0) * grid.cell;
    std::vector<std::int64_t> frontier;
    for (int k = 0; k < grid.nz; ++k)
      for (int j = 0; j < grid.ny; ++j)
        for (int i = 0; i < grid.nx; ++i)
          if (grid.onBoundary(i, j, k))
            frontier.push_back(static_cast<std::int64_t>(grid.index(i, j, k)));
    // What a chunk of the frontier found, in frontier and try order: only
    // the tries that reached (a round's tries are a dozen per frontier cell,
    // and most reach nowhere new), each chunk's lists kept from round to round.
    struct Found {
      std::ptrdiff_t cell;  // -2: reached, beyond the margin
      Vector3 p;
    };
    struct ChunkFinds {
      std::vector<Found> found;
      std::vector<double> config, tree;  // per found: its configuration, solved tree (loops)
    };
    const bool loops = eval[0].numericLoops();
    const auto nt = static_cast<std::size_t>(model.nq_tree);
    std::vector<ChunkFinds> finds;
    std::vector<std::int64_t> next;
    while (!frontier.empty() && rounds < kMaxRounds) {
      ++rounds;
      const std::size_t nf = frontier.size();
      const std::size_t chunks = (nf + kFrontierChunk - 1) / kFrontierChunk;
      if (finds.size() < chunks) finds.resize(chunks);
      auto work = [&](std::size_t chunk, int worker) {
        SampleEvaluator& e = eval[static_cast<std::size_t>(worker)];
        ChunkFinds& out = finds[chunk];
        out.found.clear();
        out.config.clear();
        out.tree.clear();
        double x[64];
        const std::size_t end = std::min(nf, (chunk + 1) * kFrontierChunk);
        for (std::size_t f = chunk * kFrontierChunk; f < end; ++f) {
          const auto from_slot =
              static_cast<std::size_t>(slot[static_cast<std::size_t>(frontier[f])]);
          const double* from = &config[from_slot * nc];
          // Loops: every step starts Newton's method from the cell's own solution.
          if (loops && !e.startFrom(from, &tree[from_slot * nt])) continue;
          detail::Stream s(
              options.seed ^ 0xA5A5A5A5ULL,
              static_cast<std::uint64_t>(rounds) << 40 ^ static_cast<std::uint64_t>(frontier[f]));
          const std::array<int, 3> at = grid.indices(static_cast<std::size_t>(frontier[f]));
          for (int t = 0; t < kTries; ++t) {
            if (t < 6) {  // towards the face neighbour across face t ...
              std::array<int, 3> d{};
              if (!grid.faceNeighbour(at, t, d) || grid.reached(d[0], d[1], d[2]) ||
                  !e.stepTowards(from, grid.center(d[0], d[1], d[2]), x))
                continue;  // ... when it is a cell no one reached yet
            } else {
              for (std::size_t c = 0; c < nc; ++c) {
                x[c] = from[c] + step[c] * (2.0 * s.next() - 1.0);
                if (coords[c].bounded)
                  x[c] = std::clamp(x[c], coords[c].lower, coords[c].lower + coords[c].width);
              }
            }
            Vector3 p;
            if (e.evaluate(x, p) != SampleStatus::Reached) continue;
            const std::ptrdiff_t c = grid.cellOf(p);
            out.found.push_back({c < 0 ? -2 : c, p});
            out.config.insert(out.config.end(), x, x + nc);
            if (loops)
              out.tree.insert(out.tree.end(), e.treeConfiguration().data(),
                              e.treeConfiguration().data() + nt);
          }
        }
      };
      detail::runChunks(chunks, threads, work, {});
      // In chunk, frontier and try order, so that the result does not depend
      // on which thread ran what.
      next.clear();
      for (std::size_t chunk = 0; chunk < chunks; ++chunk) {
        const ChunkFinds& in = finds[chunk];
        for (std::size_t h = 0; h < in.found.size(); ++h) {
          const Found& f = in.found[h];
          lo = lo.cwiseMin(f.p);
          hi = hi.cwiseMax(f.p);
          if (f.cell == -2) {
            ++escaped;
            continue;
          }
          const auto c = static_cast<std::size_t>(f.cell);
          ++grid.count[c];
          if (slot[c] >= 0) continue;
          slot[c] = static_cast<std::int32_t>(config.size() / nc);
          config.insert(config.end(), &in.config[h * nc], &in.config[h * nc] + nc);
          if (loops) tree.insert(tree.end(), &in.tree[h * nt], &in.tree[h * nt] + nt);
          next.push_back(f.cell);
          ++added;
        }
      }
      frontier.swap(next);
    }
  }
};

// The manipulability of each fine cell's configuration: per coarse cell the
// largest, and the statistics over the fine cells.
void measureCells(const Model& model, int frame, const WorkspaceOptions& options, int threads,
                  const std::vector<SampledCoordinate>& coords, const VoxelGrid& fine,
                  const LargeVector<std::int32_t>& slot, const LargeVector<double>& config,
                  WorkspaceResult& r) {
  const std::size_t nc = coords.size(), slots = config.size() / nc;
  LargeVector<double> value(slots, std::numeric_limits<double>::quiet_NaN());
  std::vector<SingularityAnalyzer> an;
  an.reserve(static_cast<std::size_t>(threads));
  for (int t = 0; t < threads; ++t) an.emplace_back(model, frame, options.singularity);
  std::vector<VectorX> q(static_cast<std::size_t>(threads), neutralConfiguration(model));
  auto work = [&](std::size_t chunk, int w) {
    SingularityMeasures m;
    VectorX& x = q[static_cast<std::size_t>(w)];
    for (std::size_t k = chunk * kChunk; k < std::min(slots, (chunk + 1) * kChunk); ++k) {
      for (std::size_t c = 0; c < nc; ++c) x(coords[c].q) = config[k * nc + c];
      if (an[static_cast<std::size_t>(w)].measure(x, m)) value[k] = m.manipulability;
    }
  };
  detail::runChunks((slots + kChunk - 1) / kChunk, threads, work, {});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.cell_manipulability.assign(r.grid.count.size(), nan);
  LargeVector<double> measured;
  measured.reserve(slots);
  for (int k = 0; k < fine.nz; ++k)
    for (int j = 0; j < fine.ny; ++j)
      for (int i = 0; i < fine.nx; ++i) {
        const std::int32_t s = slot[fine.index(i, j, k)];
        if (s < 0 || !std::isfinite(value[static_cast<std::size_t>(s)])) continue;
        const double v = value[static_cast<std::size_t>(s)];
        measured.push_back(v);
        double& cell =
            r.cell_manipulability[r.grid.index(i / 2, j / 2, r.dimension == 2 ? 0 : k / 2)];
        cell = std::isfinite(cell) ? std::max(cell, v) : v;
      }
  SampleStatistics& st = r.manipulability;
  st.count = measured.size();
  if (measured.empty()) return;
  double sum = 0.0;
  for (double v : measured) sum += v;
  st.mean = sum / static_cast<double>(measured.size());
  const auto [least, most] = std::minmax_element(measured.begin(), measured.end());
  st.min = *least;
  st.max = *most;
  // The upper median: the element a sort would put at size / 2, found in linear time.
  const auto middle = measured.begin() + static_cast<std::ptrdiff_t>(measured.size() / 2);
  std::nth_element(measured.begin(), middle, measured.end());
  st.median = *middle;
}

}  // namespace

WorkspaceResult sampleWorkspace(const Model& model, const std::string& frame,
                                const WorkspaceOptions& options) {
  return sampleWorkspace(model, model.frameId(frame), options);
}

WorkspaceResult sampleWorkspace(const Model& model, int frame, const WorkspaceOptions& options) {
  checkFrame(model, frame, "workspace");
  if (options.samples == 0) throw ArgumentError("workspace: the sample count must be positive");
  if (options.resolution < 1)
    throw ArgumentError("workspace: the resolution must be at least 1 cell, got " +
                        std::to_string(options.resolution));
  if (options.resolution > 1024)
    throw ArgumentError("workspace: a resolution of " + std::to_string(options.resolution) +
                        " cells is more than the grid can hold; at most 1024");
  if (options.samples > 100'000'000)
    throw ArgumentError("workspace: " + std::to_string(options.samples) +
                        " samples would not fit in memory; at most 100000000");
  const std::vector<SampledCoordinate> coords = detail::sampledCoordinates(model, frame);
  const std::size_t nc = coords.size();

  const std::size_t n = options.samples;
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  const int threads = detail::threadCount(options.threads, chunks);
  std::vector<SampleEvaluator> eval;
  eval.reserve(static_cast<std::size_t>(threads));
  for (int t = 0; t < threads; ++t) eval.emplace_back(model, frame, coords);

  WorkspaceResult r;
  r.frame = frame;
  r.threads = threads;
  r.samples = n;
  const auto start = std::chrono::steady_clock::now();
  auto lap = start;
  // The wall time since the last lap, s.
  auto sinceLap = [&lap] {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - lap).count();
    lap = now;
    return s;
  };
  LargeVector<Vector3> position(n);
  LargeVector<SampleStatus> status(n);
  // Per chunk: the box of its reached positions and its samples' outcomes,
  // stored once at its end (merged in chunk order below).
  struct ChunkSummary {
    Vector3 lo, hi;
    std::size_t reached = 0, no_closure = 0, passive_limit = 0;
  };
  std::vector<ChunkSummary> summary(chunks);
  auto work = [&](std::size_t chunk, int worker) {
    SampleEvaluator& e = eval[static_cast<std::size_t>(worker)];
    double x[64];
    ChunkSummary cs;
    cs.lo = Vector3::Constant(std::numeric_limits<double>::infinity());
    cs.hi = -cs.lo;
    const std::size_t end = std::min(n, (chunk + 1) * kChunk);
    for (std::size_t s = chunk * kChunk; s < end; ++s) {
      e.draw(options.seed, s, x);
      status[s] = e.evaluate(x, position[s]);
      switch (status[s]) {
        case SampleStatus::Reached:
          ++cs.reached;
          cs.lo = cs.lo.cwiseMin(position[s]);
          cs.hi = cs.hi.cwiseMax(position[s]);
          break;
        case SampleStatus::NoClosure:
          ++cs.no_closure;
          break;
        case SampleStatus::PassiveLimit:
          ++cs.passive_limit;
          break;
      }
    }
    summary[chunk] = cs;
  };
  if (nc > 64) throw ArgumentError("workspace: more than 64 joints move the frame");
  std::function<void(std::size_t, std::size_t)> report;
  if (options.progress)
    report = [&](std::size_t done, std::size_t) {
      options.progress(std::min(n, done * kChunk), n);
    };
  detail::runChunks(chunks, threads, work, report);
  r.phase_seconds.sampling = sinceLap();

  Vector3 lo = Vector3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const ChunkSummary& cs : summary) {
    r.reached += cs.reached;
    r.closure_failures += cs.no_closure;
    r.limit_violations += cs.passive_limit;
    lo = lo.cwiseMin(cs.lo);
    hi = hi.cwiseMax(cs.hi);
  }
  if (r.reached == 0) {
    r.dimension = 0;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  }
  const Matrix3 axes = gridAxes(position, status, r.reached, r.dimension, threads);
  VoxelGrid fine = fineGrid(position, status, axes, r.dimension, options.resolution, threads);
  // Each sample's cell, on every thread. Then the cells' counts and each
  // cell's first sample, a stripe of cells per thread, each thread reading
  // every sample's cell in sample order and writing its own cells only (no
  // atomic operation and no cache line shared: the cells are random, and
  // threads adding into one array took longer than one thread alone), so the
  // same whatever the thread count. Then the reached cells' slots in cell
  // order, each with the configuration of the cell's first sample.
  LargeVector<std::ptrdiff_t> cell_of(n);
  detail::runChunks(chunks, threads,
                    [&](std::size_t c, int) {
                      for (std::size_t s = c * kChunk; s < std::min(n, (c + 1) * kChunk); ++s)
                        cell_of[s] = status[s] == SampleStatus::Reached
                                         ? fine.cellOf(position[s])
                                         : -1;  // (-1 too, rounding, outside the grid)
                    },
                    {});
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  const std::size_t cells = fine.count.size();
  LargeVector<std::uint32_t> first(cells, kNone);
  const auto stripes = static_cast<std::size_t>(threads);
  detail::runChunks(stripes, threads,
                    [&](std::size_t t, int) {
                      const auto from = static_cast<std::ptrdiff_t>(cells * t / stripes);
                      const auto to = static_cast<std::ptrdiff_t>(cells * (t + 1) / stripes);
                      for (std::size_t s = 0; s < n; ++s) {
                        const std::ptrdiff_t c = cell_of[s];
                        if (c < from || c >= to) continue;
                        const auto k = static_cast<std::size_t>(c);
                        ++fine.count[k];
                        if (first[k] == kNone) first[k] = static_cast<std::uint32_t>(s);
                      }
                    },
                    {});
  LargeVector<std::int32_t> slot(fine.count.size(), -1);
  LargeVector<std::uint32_t> slot_sample;  // per slot: the sample whose configuration it keeps
  slot_sample.reserve(std::min(n, first.size()));
  for (std::size_t c = 0; c < first.size(); ++c) {
    if (first[c] == kNone) continue;
    slot[c] = static_cast<std::int32_t>(slot_sample.size());
    slot_sample.push_back(first[c]);
  }
  LargeVector<double> config(slot_sample.size() * nc);
  detail::runChunks((slot_sample.size() + kChunk - 1) / kChunk, threads,
                    [&](std::size_t c, int worker) {
                      const SampleEvaluator& e = eval[static_cast<std::size_t>(worker)];
                      for (std::size_t k = c * kChunk;
                           k < std::min(slot_sample.size(), (c + 1) * kChunk); ++k)
                        e.draw(options.seed, slot_sample[k], &config[k * nc]);
                    },
                    {});
  // Numeric loops: the solved tree configuration of each cell's sample, from
  // the assembly configuration as when it was sampled.
  LargeVector<double> tree;
  if (r.dimension >= 2 && eval[0].numericLoops()) {
    const auto nt = static_cast<std::size_t>(model.nq_tree);
    const std::size_t slots = config.size() / nc;
    tree.resize(slots * nt);
    auto solve = [&](std::size_t chunk, int worker) {
      SampleEvaluator& e = eval[static_cast<std::size_t>(worker)];
      e.startFromAssembly();
      Vector3 p;
      for (std::size_t k = chunk * kChunk; k < std::min(slots, (chunk + 1) * kChunk); ++k) {
        e.evaluate(&config[k * nc], p);
        std::copy_n(e.treeConfiguration().data(), nt, &tree[k * nt]);
      }
    };
    detail::runChunks((slots + kChunk - 1) / kChunk, threads, solve, {});
  }
  r.phase_seconds.binning = sinceLap();
  if (r.dimension >= 2) {
    Expansion x{model, coords, eval, options, fine, config, slot, tree, lo, hi};
    x.run(threads);
    r.expansion_rounds = x.rounds;
    r.expansion_cells = x.added;
    if (x.rounds == kMaxRounds)
      r.warnings.push_back("the expansion of the sampled cells stopped after " +
                           std::to_string(kMaxRounds) + " rounds: the measure may be low");
    if (x.escaped > 0)
      r.warnings.push_back(std::to_string(x.escaped) +
                           " positions found around the sampled ones lie beyond the grid's margin:"
                           " the measure may be low; use more samples");
  }
  r.bounding_box_min = lo;
  r.bounding_box_max = hi;
  r.grid = coarseGrid(fine, r.dimension);
  r.phase_seconds.expansion = sinceLap();
  if (options.manipulability)
    measureCells(model, frame, options, threads, coords, fine, slot, config, r);
  r.phase_seconds.manipulability = sinceLap();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (r.dimension < 2) return r;
  r.measure_coarse = cellMeasure(r.grid, r.dimension);
  r.measure_fine = cellMeasure(fine, r.dimension);
  r.uncertainty = std::abs(r.measure_fine - r.measure_coarse);
  (r.dimension == 3 ? r.volume : r.area) = std::max(0.0, 2.0 * r.measure_fine - r.measure_coarse);
  return r;
}

}  // namespace modyn
