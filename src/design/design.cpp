// The design driver: enumeration or genetic search, evaluation on a thread
// pool, ranking (docs/design.md).
#include "modyn/design/design.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <numeric>
#include <random>
#include <sstream>

#include "math/parallel_chunks.hpp"
#include "modyn/errors.hpp"

namespace modyn::design {

const char* toString(Method m) {
  return m == Method::Enumerate ? "enumerate" : "genetic";
}

std::vector<Evaluation> evaluateAll(const Evaluator& evaluator, const std::vector<Candidate>& cs,
                                    int threads,
                                    const std::function<void(std::size_t, std::size_t)>& progress) {
  std::vector<Evaluation> out(cs.size());
  // Each result depends on its candidate only (its IK seed is its signature's hash).
  detail::runChunks(
      cs.size(), detail::threadCount(threads, cs.size()),
      [&](std::size_t i, int) { out[i] = evaluator.evaluate(cs[i]); }, progress);
  return out;
}

std::string DesignResult::failureMessage(const Task& task) const {
  std::ostringstream s;
  s.precision(4);
  if (evaluations == 0) {
    s << task.source << ": the inventory admits no assembly within the limits (a chain of n joint "
      << "modules needs n - 1 link modules between them and 2n + 1 modules in all)";
    return s.str();
  }
  for (size_t k = 0; k < nearest.size(); ++k) {
    if (nearest[k].reached) continue;
    s << task.source << ':' << task.poses[k].line << ": no assembly of this inventory reaches pose "
      << k + 1 << "; the nearest miss is " << nearest[k].position_error << " m by "
      << nearest[k].assembly;
    return s.str();
  }
  s << task.source << ": no assembly of this inventory does the whole task";
  if (!ranking.empty())
    s << "; the nearest, " << ranking.front().description << ", fails at "
      << ranking.front().evaluation.reason;
  return s.str();
}

namespace {

// The genetic search over chains (docs/design.md#the-genetic-search).
class Genetic {
 public:
  Genetic(const SearchSpace& s, const Evaluator& ev, const DesignOptions& o)
      : s_(s), ev_(ev), o_(o), rng_(o.seed) {}

  void run(std::vector<Candidate>& cands, std::vector<Evaluation>& evals) {
    const GeneticOptions& g = o_.genetic;
    std::vector<Candidate> pop;
    for (int tries = 0; static_cast<int>(pop.size()) < g.population && tries < 100 * g.population;
         ++tries) {
      Candidate c;
      if (randomCandidate(c)) pop.push_back(c);
    }
    if (pop.empty())
      throw ArgumentError(
          "the genetic search found no assembly within the inventory and the limits");
    for (int gen = 0; gen <= g.generations; ++gen) {
      std::vector<int> rank = evaluate(pop, cands, evals);
      if (o_.progress)
        o_.progress(static_cast<std::size_t>(gen), static_cast<std::size_t>(g.generations));
      if (gen == g.generations) break;
      // rank[i]: index in evals of pop[i]; order the population, best first.
      std::vector<size_t> order(pop.size());
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        return better(evals[static_cast<size_t>(rank[a])], evals[static_cast<size_t>(rank[b])]);
      });
      std::vector<Candidate> next;
      for (int e = 0; e < g.elite && e < static_cast<int>(order.size()); ++e)
        next.push_back(pop[order[static_cast<size_t>(e)]]);
      const auto pick = [&]() -> const Candidate& {
        std::uniform_int_distribution<size_t> u(0, pop.size() - 1);
        const size_t a = u(rng_), b = u(rng_);
        return better(evals[static_cast<size_t>(rank[b])], evals[static_cast<size_t>(rank[a])])
                   ? pop[b]
                   : pop[a];
      };
      std::uniform_real_distribution<double> p(0.0, 1.0);
      while (static_cast<int>(next.size()) < g.population) {
        Candidate child = pick();
        if (p(rng_) < g.crossover) child = cross(child, pick());
        if (p(rng_) < g.mutation) child = mutate(child);
        next.push_back(child);
      }
      pop = std::move(next);
    }
  }

 private:
  // Evaluate the individuals not seen before (in parallel); each one's index in evals.
  std::vector<int> evaluate(const std::vector<Candidate>& pop, std::vector<Candidate>& cands,
                            std::vector<Evaluation>& evals) {
    std::vector<int> index(pop.size(), -1);
    std::vector<Candidate> fresh;
    std::vector<std::vector<std::int64_t>> sigs;
    for (size_t i = 0; i < pop.size(); ++i) {
      std::vector<std::int64_t> sg = signature(s_, pop[i]);
      const auto it = seen_.find(sg);
      if (it != seen_.end()) {
        index[i] = it->second;
        continue;
      }
      const auto f = std::find(sigs.begin(), sigs.end(), sg);
      if (f == sigs.end()) {
        sigs.push_back(sg);
        fresh.push_back(pop[i]);
      }
    }
    std::vector<Evaluation> got = evaluateAll(ev_, fresh, o_.threads);
    for (size_t k = 0; k < fresh.size(); ++k) {
      seen_[sigs[k]] = static_cast<int>(evals.size());
      cands.push_back(fresh[k]);
      evals.push_back(std::move(got[k]));
    }
    for (size_t i = 0; i < pop.size(); ++i)
      if (index[i] < 0) index[i] = seen_.at(signature(s_, pop[i]));
    return index;
  }

  int uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }

  bool randomCandidate(Candidate& c) {
    const int n = uniform(1, s_.max_dof);
    std::vector<int> joints, links;
    for (size_t i = 0; i < s_.joint_modules.size(); ++i)
      for (int k = 0; k < s_.joint_counts[i]; ++k) joints.push_back(s_.joint_modules[i]);
    std::shuffle(joints.begin(), joints.end(), rng_);
    if (static_cast<int>(joints.size()) < n) return false;
    c.joints.assign(joints.begin(), joints.begin() + n);
    c.links.clear();
    for (int k = 0; k + 1 < n; ++k) c.links.push_back(randomLink());
    return s_.admits(c);
  }

  // A link module drawn first (so that a module with many ports is not
  // favoured), then its ports.
  LinkChoice randomLink() {
    const int m = s_.link_modules[static_cast<size_t>(
        uniform(0, static_cast<int>(s_.link_modules.size()) - 1))];
    int first = -1, count = 0;
    for (size_t i = 0; i < s_.link_options.size(); ++i)
      if (s_.link_options[i].module == m) {
        if (first < 0) first = static_cast<int>(i);
        ++count;
      }
    return s_.link_options[static_cast<size_t>(first) + static_cast<size_t>(uniform(0, count - 1))];
  }

  Candidate cross(const Candidate& a, const Candidate& b) {
    for (int tries = 0; tries < 10; ++tries) {
      const int i = uniform(0, a.dof() - 1), j = uniform(0, b.dof() - 1);
      Candidate c;
      c.joints.assign(a.joints.begin(), a.joints.begin() + i);
      c.joints.insert(c.joints.end(), b.joints.begin() + j, b.joints.end());
      c.links.assign(a.links.begin(), a.links.begin() + i);
      c.links.insert(c.links.end(), b.links.begin() + j, b.links.end());
      if (s_.admits(c)) return c;
    }
    return a;
  }

  Candidate mutate(const Candidate& a) {
    for (int tries = 0; tries < 20; ++tries) {
      Candidate c = a;
      const int n = c.dof();
      switch (uniform(0, 4)) {
        case 0:  // another joint module
          c.joints[static_cast<size_t>(uniform(0, n - 1))] = s_.joint_modules[static_cast<size_t>(
              uniform(0, static_cast<int>(s_.joint_modules.size()) - 1))];
          break;
        case 1:  // another link module or ports
          if (n < 2) continue;
          c.links[static_cast<size_t>(uniform(0, n - 2))] = randomLink();
          break;
        case 2: {  // one more joint (and link) somewhere
          if (s_.link_modules.empty()) continue;
          const int at = uniform(0, n - 1);
          c.joints.insert(c.joints.begin() + at,
                          s_.joint_modules[static_cast<size_t>(
                              uniform(0, static_cast<int>(s_.joint_modules.size()) - 1))]);
          c.links.insert(c.links.begin() + std::min(at, n - 1), randomLink());
          break;
        }
        case 3: {  // one joint (and link) fewer
          if (n < 2) continue;
          const int at = uniform(0, n - 1);
          c.joints.erase(c.joints.begin() + at);
          c.links.erase(c.links.begin() + std::min(at, n - 2));
          break;
        }
        default:  // two joints swapped
          if (n < 2) continue;
          std::swap(c.joints[static_cast<size_t>(uniform(0, n - 1))],
                    c.joints[static_cast<size_t>(uniform(0, n - 1))]);
          break;
      }
      if (s_.admits(c) && !(c == a)) return c;
    }
    return a;
  }

  const SearchSpace& s_;
  const Evaluator& ev_;
  const DesignOptions& o_;
  std::mt19937_64 rng_;
  std::map<std::vector<std::int64_t>, int> seen_;
};

}  // namespace

DesignResult runDesign(const modular::Catalogue& catalogue, const Task& task,
                       const DesignOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  checkTask(task, catalogue);
  const SearchSpace space = makeSearchSpace(catalogue, task, options.max_modules, options.max_dof);
  const Evaluator evaluator(space, task, options.objective);
  DesignResult r;
  r.method = options.method;
  r.sequences = countSequences(space);
  std::vector<Candidate> cands;
  std::vector<Evaluation> evals;
  if (space.max_dof < 1) {
    // Nothing to search (max_modules below 3, say): no evaluations.
  } else if (options.method == Method::Enumerate) {
    Enumeration en = enumerateAssemblies(space, options.max_sequences);
    r.distinct = en.candidates.size();
    cands = std::move(en.candidates);
    evals = evaluateAll(evaluator, cands, options.threads, options.progress);
  } else {
    Genetic(space, evaluator, options).run(cands, evals);
  }
  r.evaluations = evals.size();
  std::vector<size_t> order(evals.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return better(evals[a], evals[b]); });
  r.nearest.assign(task.poses.size(),
                   NearestMiss{std::numeric_limits<double>::infinity(), 0.0, ""});
  for (size_t i : order) {
    if (evals[i].feasible) ++r.feasible;
    for (size_t k = 0; k < evals[i].poses.size(); ++k) {
      if (evals[i].poses[k].reached) r.nearest[k].reached = true;
      if (evals[i].poses[k].position_error < r.nearest[k].position_error) {
        r.nearest[k] = {evals[i].poses[k].position_error, evals[i].poses[k].orientation_error,
                        space.describe(cands[i]), r.nearest[k].reached};
      }
    }
  }
  for (size_t i : order) {
    if (r.ranking.size() >= options.keep) break;
    if (r.feasible > 0 && !evals[i].feasible) break;
    r.ranking.push_back({cands[i], space.describe(cands[i]), evals[i]});
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace modyn::design
