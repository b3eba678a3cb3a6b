// Lemma 1 and Assumption 1 on the communication graph.
#include <gtest/gtest.h>

#include "ptnsb/checks/assumptions.hpp"
#include "test_support.hpp"

namespace ptnsb {
namespace {

TEST(Lemma1, ChainGraphGivesPEqualsDiag4321) {
  const Lemma1 lemma = compute_lemma1(testing::scene("paper-corrected"));
  ASSERT_TRUE(lemma.computed) << lemma.why_not;
  ASSERT_EQ(lemma.p.size(), 4);
  EXPECT_NEAR(lemma.p[0], 4, 1e-12);
  EXPECT_NEAR(lemma.p[1], 3, 1e-12);
  EXPECT_NEAR(lemma.p[2], 2, 1e-12);
  EXPECT_NEAR(lemma.p[3], 1, 1e-12);
  EXPECT_TRUE(lemma.Q_positive_definite);
  EXPECT_GT(lemma.lambda_min_Q, 0);
  EXPECT_NEAR(lemma.alpha_bound_paper, 4 / lemma.lambda_max_Q, 1e-12);
  EXPECT_NEAR(lemma.alpha_bound_usual, 4 / lemma.lambda_min_Q, 1e-12);
  EXPECT_GE(lemma.alpha_bound_usual, lemma.alpha_bound_paper);
}

TEST(Assumption1, UnreachableFollowerIsNamed) {
  // Follower 4 receives only from 3, follower 3 from nobody: both unreachable.
  const Model model = testing::scene(
      "paper-corrected", {{"graph.edges", "[[L, \"1\"], [\"1\", \"2\"], [\"3\", \"4\"]]"}});
  EXPECT_EQ(model.graph.unreachable_from_leader(), (std::vector<int>{2, 3}));
  const Lemma1 lemma = compute_lemma1(model);
  EXPECT_FALSE(lemma.computed);
  bool flagged = false;
  for (const Finding& f : check_model(model)) {
    if (f.code == "assumption1_unreachable") {
      flagged = true;
      EXPECT_NE(f.message.find("'3', '4'"), std::string::npos) << f.message;
    }
  }
  EXPECT_TRUE(flagged);
  EXPECT_TRUE(testing::scene("paper-corrected").graph.unreachable_from_leader().empty());
}

// The map form of an edge, as docs/scenes.md gives it, with and without a weight: the first
// edge without one made yaml-cpp throw its internal "invalid node" (a missing key's node of a
// const map assigned to another node).
TEST(Graph, EdgesAsMapsWithAndWithoutWeights) {
  const Model model = load_scene_text(R"(time: {dt: 0.01, duration: 0.1}
parameters: {gamma: 1, R: 0.5}
leader: {input: ["0", "0"]}
followers:
  - {name: a, start: [1, 0], offset: [1, 0]}
  - {name: b, start: [-1, 0], offset: [-1, 0]}
graph: {edges: [{from: L, to: a}, {from: a, to: b, weight: 0.5}]}
)",
                                      "map-edges.yaml");
  EXPECT_EQ(model.graph.leader_weight(0), 1.0);
  EXPECT_EQ(model.graph.leader_weight(1), 0.0);
  ASSERT_EQ(model.graph.neighbours_end(1) - model.graph.neighbours_begin(1), 1);
  EXPECT_EQ(model.graph.neighbours_begin(1)->sender, 0);
  EXPECT_EQ(model.graph.neighbours_begin(1)->weight, 0.5);
}

TEST(Graph, AdjacencyListsMatchTheEdges) {
  const Graph g(3, {{kLeader, 0, 2.0}, {0, 1, 1.0}, {2, 1, 0.5}, {1, 2, 1.0}});
  EXPECT_EQ(g.leader_weight(0), 2.0);
  EXPECT_EQ(g.in_weight(1), 1.5);
  EXPECT_EQ(g.neighbours_end(1) - g.neighbours_begin(1), 2);
  EXPECT_EQ(g.neighbours_begin(2)->sender, 1);
  EXPECT_EQ(g.neighbours_end(0) - g.neighbours_begin(0), 0);
}

}  // namespace
}  // namespace ptnsb
