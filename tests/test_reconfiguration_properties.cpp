// Random connect / disconnect / init() sequences on a pool of components,
// checked against the test's own bookkeeping of the connections: init()
// succeeds exactly when every component reachable from the base hangs from one
// parent; then the model has one coordinate per reachable joint and every
// link frame where the test's own walk of the connections puts it. A failed
// init() leaves the previous model and its Data usable.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "modyn/algorithms/dynamics.hpp"
#include "modyn/algorithms/kinematics.hpp"
#include "modyn/manipulator.hpp"
#include "support/test_models.hpp"

using namespace modyn;

namespace {

struct Edge {
  Connector* b;  // B side (towards the base)
  Connector* a;  // A side
};

struct Pool {
  Base base{"base"};
  std::vector<std::unique_ptr<RevoluteJoint>> joints;
  std::vector<std::unique_ptr<Link>> links;
  std::vector<std::unique_ptr<FixedJoint>> fixed;
  std::vector<Connector*> bs, as;
  // What the test placed where, for its own walk: frame_b in frame_a at q = 0.
  std::map<const Component*, Transform> offset;

  explicit Pool(std::mt19937_64& rng) {
    base.setPlacement(test::randomTransform(rng, 0.3));
    bs.push_back(&base.frame_b);
    for (int k = 0; k < 6; ++k) {
      const std::string index = std::to_string(k);
      joints.push_back(std::make_unique<RevoluteJoint>(test::randomVector(rng, 3).normalized(),
                                                       DRIVEN, std::string("j").append(index)));
      links.push_back(std::make_unique<Link>(test::randomTransform(rng),
                                             test::randomMassProperties(rng),
                                             std::string("l").append(index)));
      offset[joints.back().get()] = Transform::Identity();
      offset[links.back().get()] = links.back()->placement();
      bs.push_back(&joints.back()->frame_b);
      as.push_back(&joints.back()->frame_a);
      bs.push_back(&links.back()->frame_b);
      as.push_back(&links.back()->frame_a);
    }
    for (int k = 0; k < 2; ++k) {
      fixed.push_back(std::make_unique<FixedJoint>(test::randomTransform(rng),
                                                   std::string("f").append(std::to_string(k))));
      offset[fixed.back().get()] = fixed.back()->placement();
      bs.push_back(&fixed.back()->frame_b);
      as.push_back(&fixed.back()->frame_a);
    }
  }
};

// What init() must do, from the test's own edge list.
struct Expectation {
  bool valid = true;
  int joints = 0;
  std::map<std::string, Transform>
      link_frames;  // world pose of each reachable link's frame_b at q = 0
};

Expectation expect(const Pool& pool, const std::vector<Edge>& edges) {
  Expectation e;
  std::map<const Component*, std::vector<const Edge*>> incident;
  std::map<const Component*, int> parents;
  for (const Edge& x : edges) {
    incident[&x.b->owner()].push_back(&x);
    incident[&x.a->owner()].push_back(&x);
    ++parents[&x.a->owner()];
  }
  // Reachable set, through connections in either direction.
  std::set<const Component*> reach{&pool.base};
  std::vector<const Component*> todo{&pool.base};
  while (!todo.empty()) {
    const Component* c = todo.back();
    todo.pop_back();
    for (const Edge* x : incident[c])
      for (const Component* o : {&x->b->owner(), &x->a->owner()})
        if (reach.insert(o).second) todo.push_back(o);
  }
  for (const Component* c : reach)
    if (c != &pool.base && parents[c] != 1) e.valid = false;
  if (!e.valid) return e;
  // A tree: walk it from the base composing the placements.
  std::vector<std::pair<const Component*, Transform>> stack{{&pool.base, pool.base.placement()}};
  while (!stack.empty()) {
    auto [c, out] = stack.back();  // out: world pose of c's frame_b
    stack.pop_back();
    if (c->kind() == ComponentKind::Joint) ++e.joints;
    if (c->kind() == ComponentKind::Link) e.link_frames[c->fullName()] = out;
    for (const Edge* x : incident[c]) {
      if (&x->b->owner() != c) continue;
      const Component* child = &x->a->owner();
      stack.emplace_back(child, out * pool.offset.at(child));
    }
  }
  return e;
}

}  // namespace

TEST(ReconfigurationProperties, RandomConnectDisconnectInitSequences) {
  int successes = 0, failures = 0;
  for (int seed = 0; seed < 12; ++seed) {
    std::mt19937_64 rng(100 + seed);
    Pool pool(rng);
    Manipulator robot("pool");
    connect(robot, pool.base);
    std::vector<Edge> edges;
    std::uint64_t last_good = 0;  // id of the model of the last successful init()
    std::uniform_int_distribution<int> coin(0, 2);
    for (int step = 0; step < 60; ++step) {
      if (coin(rng) != 0 || edges.empty()) {
        Connector* b = pool.bs[std::uniform_int_distribution<size_t>(0, pool.bs.size() - 1)(rng)];
        Connector* a = pool.as[std::uniform_int_distribution<size_t>(0, pool.as.size() - 1)(rng)];
        if (&b->owner() == &a->owner()) continue;
        bool joined = false;
        for (const Edge& x : edges) joined |= x.b == b && x.a == a;
        if (joined) {
          EXPECT_THROW(connect(*b, *a), ModelError);
          continue;
        }
        connect(*b, *a);
        edges.push_back({b, a});
      } else {
        const size_t k = std::uniform_int_distribution<size_t>(0, edges.size() - 1)(rng);
        disconnect(*edges[k].b, *edges[k].a);
        edges.erase(edges.begin() + static_cast<std::ptrdiff_t>(k));
      }
      const Expectation e = expect(pool, edges);
      bool ok = true;
      try {
        robot.init();
      } catch (const ModelError&) {
        ok = false;
      }
      ASSERT_EQ(ok, e.valid) << "seed " << seed << " step " << step;
      if (!ok) {
        ++failures;
        // The previous model (if any) is still there and evaluates.
        if (last_good != 0) {
          ASSERT_TRUE(robot.initialized());
          EXPECT_EQ(robot.model().id, last_good);
          const Model& m = robot.model();
          const VectorX z = VectorX::Zero(m.nv);
          EXPECT_EQ(rnea(m, robot.data(), neutralConfiguration(m), z, z).size(), m.nv);
        }
        continue;
      }
      ++successes;
      const Model& m = robot.model();
      last_good = m.id;
      EXPECT_EQ(m.nv, e.joints);
      robot.do_position(neutralConfiguration(m));
      for (const auto& [name, T] : e.link_frames) {
        const Transform& got = robot.framePose(name);
        EXPECT_LT((got.R - T.R).norm() + (got.p - T.p).norm(), 1e-12) << name << " seed " << seed;
      }
    }
  }
  // Both outcomes were exercised.
  EXPECT_GT(successes, 50);
  EXPECT_GT(failures, 50);
}
