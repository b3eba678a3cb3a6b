// Procedural crowd scenes: the antipodal swap, crossing squads, the dense permutation, mixed radii
// and generated starts for listed followers, each against its definition; their errors; and the
// shipped crowd scenes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "ptnsb/checks/assumptions.hpp"
#include "ptnsb/scene/procedural.hpp"
#include "test_support.hpp"

namespace ptnsb {
namespace {

using testing::scene_error_of;

// Every pair's distance against its radii, by brute force.
void expect_no_overlap(const std::vector<Follower>& followers) {
  for (std::size_t i = 0; i < followers.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      const double d = (followers[i].start - followers[j].start).norm();
      ASSERT_GT(d, followers[i].radius + followers[j].radius) << "followers " << j << ", " << i;
    }
  }
}

FollowerPattern antipodal(int count, double circle_radius, Vec2 center) {
  FollowerPattern f;
  f.count = count;
  f.offsets.shape = OffsetPattern::Shape::antipodal;
  f.starts.shape = StartPattern::Shape::circle;
  f.starts.circle_radius = circle_radius;
  f.starts.center = center;
  return f;
}

TEST(CrowdShapes, AntipodalTargetsAreTheAntipodesOfTheStartsOnTheCircle) {
  const Vec2 center(1.5, -0.5), leader(0.25, 2.0);  // the leader need not stand at the centre
  for (int count : {2, 3, 16, 17}) {
    const std::vector<Follower> followers =
        generate_followers(antipodal(count, 2, center), 1, leader);
    ASSERT_EQ(static_cast<int>(followers.size()), count);
    for (int i = 0; i < count; ++i) {
      const Vec2 start = followers[i].start, target = leader + followers[i].offset;
      EXPECT_NEAR((start - center).norm(), 2, 1e-12) << "follower " << i;
      EXPECT_NEAR((target - center).norm(), 2, 1e-12) << "follower " << i;
      EXPECT_NEAR((start + target - 2.0 * center).norm(), 0, 1e-12) << "follower " << i;
      if (count % 2 == 0) {  // the antipode is another follower's start: a swap
        EXPECT_NEAR((target - followers[(i + count / 2) % count].start).norm(), 0, 1e-12);
      }
    }
    expect_no_overlap(followers);
  }
}

TEST(CrowdShapes, PermutationTargetsAreASeededShuffleOfTheStarts) {
  FollowerPattern f;
  f.count = 100;
  f.offsets.shape = OffsetPattern::Shape::permutation;
  f.starts.shape = StartPattern::Shape::jittered_grid;
  f.starts.spacing = 0.6;
  std::vector<int> orders[2];
  for (std::uint64_t seed : {1u, 2u}) {
    const std::vector<Follower> followers = generate_followers(f, seed);
    std::set<int> used;
    for (const Follower& x : followers) {
      const Vec2 target = x.offset;  // the leader starts at the origin
      int match = -1;
      for (int j = 0; j < f.count; ++j) {
        if (followers[j].start == target) match = j;
      }
      ASSERT_GE(match, 0) << "a target that is no start";
      EXPECT_TRUE(used.insert(match).second) << "start " << match << " is two followers' target";
      orders[seed - 1].push_back(match);
    }
    int fixed = 0;
    for (int i = 0; i < f.count; ++i) fixed += orders[seed - 1][i] == i;
    EXPECT_LT(fixed, 10) << "hardly shuffled";
    EXPECT_EQ(generate_followers(f, seed)[7].offset, followers[7].offset);  // seeded
  }
  EXPECT_NE(orders[0], orders[1]);
  // Around a leader elsewhere, the targets are the same points.
  const Vec2 leader(0.3, -0.7);
  const std::vector<Follower> moved = generate_followers(f, 1, leader);
  for (int i = 0; i < f.count; ++i) {
    EXPECT_NEAR((leader + moved[i].offset - moved[orders[0][i]].start).norm(), 0, 1e-12);
  }
}

// The segment from a to b and the one from c to d intersect.
bool segments_cross(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  auto cross = [](Vec2 u, Vec2 v) { return u.x() * v.y() - u.y() * v.x(); };
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return d1 * d2 <= 0 && d3 * d4 <= 0;
}

double distance_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (p - (a + t * (b - a))).norm();
}

TEST(CrowdShapes, SquadsCrossAtRightAnglesThroughTheCentreAndStayApart) {
  const Vec2 center(0.5, 1.0);
  for (int count : {2, 9, 32, 51}) {
    FollowerPattern f;
    f.count = count;
    f.offsets.shape = OffsetPattern::Shape::crossing;
    f.starts.shape = StartPattern::Shape::squads;
    f.starts.spacing = 0.6;
    f.starts.center = center;
    const std::vector<Follower> followers = generate_followers(f, 1);  // the smallest distance
    const int size_a = (count + 1) / 2;
    double a_to_centre = 1e9, b_to_centre = 1e9;
    for (int i = 0; i < count; ++i) {
      const Vec2 move = followers[i].offset - followers[i].start;  // leader at the origin
      if (i < size_a) {
        EXPECT_GT(move.x(), 0);  // squad A: left to right
        EXPECT_EQ(move.y(), 0);
        a_to_centre = std::min(
            a_to_centre, distance_to_segment(center, followers[i].start, followers[i].offset));
      } else {
        EXPECT_EQ(move.x(), 0);  // squad B: bottom to top
        EXPECT_GT(move.y(), 0);
        b_to_centre = std::min(
            b_to_centre, distance_to_segment(center, followers[i].start, followers[i].offset));
        for (int a = 0; a < size_a; ++a) {  // every B path crosses every A path
          EXPECT_TRUE(segments_cross(followers[a].start, followers[a].offset, followers[i].start,
                                     followers[i].offset))
              << "N = " << count << ": paths of followers " << a << " and " << i;
        }
      }
    }
    EXPECT_LE(a_to_centre, 0.3 + 1e-12) << "N = " << count;
    EXPECT_LE(b_to_centre, 0.3 + 1e-12) << "N = " << count;
    // At least `spacing` apart at the start and in the formation.
    for (int i = 0; i < count; ++i) {
      for (int j = 0; j < i; ++j) {
        EXPECT_GE((followers[i].start - followers[j].start).norm(), 0.6 - 1e-12);
        EXPECT_GE((followers[i].offset - followers[j].offset).norm(), 0.6 - 1e-12);
      }
    }
  }
}

TEST(CrowdShapes, MixedRadiiAreSeededUniformInTheRangeAndNeverOverlap) {
  FollowerPattern f = antipodal(64, 4, Vec2(0, 0));
  f.radius = 0.05;
  f.radius_max = 0.15;
  const std::vector<Follower> a = generate_followers(f, 3), b = generate_followers(f, 3),
                              c = generate_followers(f, 4);
  double smallest = 1, largest = 0;
  bool other_seed_differs = false;
  for (int i = 0; i < f.count; ++i) {
    EXPECT_GE(a[i].radius, 0.05);
    EXPECT_LT(a[i].radius, 0.15);
    EXPECT_EQ(a[i].radius, b[i].radius);
    other_seed_differs = other_seed_differs || a[i].radius != c[i].radius;
    smallest = std::min(smallest, a[i].radius);
    largest = std::max(largest, a[i].radius);
  }
  EXPECT_TRUE(other_seed_differs);
  EXPECT_LT(smallest, 0.07);  // spread over the range, not one value
  EXPECT_GT(largest, 0.13);
  // Every start shape keeps bodies of the actual radii apart.
  for (auto shape : {StartPattern::Shape::jittered_grid, StartPattern::Shape::jittered_offsets,
                     StartPattern::Shape::random_box, StartPattern::Shape::circle,
                     StartPattern::Shape::squads}) {
    FollowerPattern g = f;
    g.count = 200;
    g.offsets = {OffsetPattern::Shape::grid, 0.7, 0};
    g.starts.shape = shape;
    g.starts.spacing = 0.32;
    g.starts.jitter = 0.005;
    g.starts.size = Vec2(8, 8);
    g.starts.min_spacing = 0.31;
    g.starts.circle_radius = 10;
    expect_no_overlap(generate_followers(g, 5));
  }
  // The circle's condition uses the radii of neighbouring pairs, not twice the largest radius:
  // just above the exact threshold it is accepted, just below it is refused at starts.radius.
  double pair_sum = 0;
  for (int i = 0; i < f.count; ++i) {
    pair_sum = std::max(pair_sum, a[i].radius + a[(i + 1) % f.count].radius);
  }
  const double threshold = pair_sum / (2 * std::sin(std::numbers::pi / f.count));
  EXPECT_LT(threshold * (1 + 1e-9), 2 * largest / (2 * std::sin(std::numbers::pi / f.count)));
  f.starts.circle_radius = threshold * (1 + 1e-9);
  expect_no_overlap(generate_followers(f, 3));
  f.starts.circle_radius = threshold * (1 - 1e-9);
  try {
    generate_followers(f, 3);
    FAIL() << "expected a PatternError";
  } catch (const PatternError& e) {
    EXPECT_EQ(e.key(), "starts.radius");
  }
}

TEST(CrowdShapes, GeneratedStartsOfListedFollowersChangeWithTheSeedAndNeverOverlap) {
  const Model paper = testing::scene("paper-corrected");
  std::set<std::pair<double, double>> first_starts;
  for (int seed = 1; seed <= 50; ++seed) {
    const Model m =
        testing::scene("paper-random-starts", {{"generate.seed", std::to_string(seed)}});
    ASSERT_EQ(m.follower_count(), 4);
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(m.followers[i].offset, paper.followers[i].offset);
      EXPECT_EQ(m.followers[i].radius, paper.followers[i].radius);
      EXPECT_LE(std::abs(m.followers[i].start.x()), 1.0);
      EXPECT_LE(std::abs(m.followers[i].start.y()), 1.0);
      for (int j = 0; j < i; ++j) {
        EXPECT_GE((m.followers[i].start - m.followers[j].start).norm(), 0.25);
      }
    }
    first_starts.emplace(m.followers[0].start.x(), m.followers[0].start.y());
  }
  EXPECT_EQ(first_starts.size(), 50u) << "the seed does not change the starts";
  const Model again = testing::scene("paper-random-starts", {{"generate.seed", "7"}});
  const Model same = testing::scene("paper-random-starts", {{"generate.seed", "7"}});
  for (int i = 0; i < 4; ++i) EXPECT_EQ(again.followers[i].start, same.followers[i].start);
}

// A generated scene around `followers` (a YAML block at the indentation of generate's keys).
std::string generated_crowd(const std::string& followers) {
  return "time: {dt: 0.01, duration: 1}\n"
         "leader: {input: [\"0\", \"0\"]}\n"
         "generate:\n" +
         followers + "  graph: {type: star}\n";
}

TEST(CrowdErrors, EveryBadCrowdInputNamesItsLineAndKey) {
  EXPECT_TRUE(testing::contains(
      scene_error_of(generated_crowd("  followers:\n"
                                     "    count: 16\n"
                                     "    offsets: {shape: antipodal}\n"
                                     "    starts: {shape: circle, radius: 0.3}\n")),
      "bad.yaml:7:37: generate.followers.starts.radius: radius = 0.3 is too small "
      "for 16 followers: neighbours on the circle are 2 radius sin(pi/N) = "))
      << "circle too small";
  EXPECT_EQ(scene_error_of(generated_crowd("  followers:\n"
                                           "    count: 16\n"
                                           "    offsets: {shape: antipodal}\n"
                                           "    starts: {shape: random_box, size: [5, 5], "
                                           "min_spacing: 0.3}\n")),
            "bad.yaml:6:22: generate.followers.offsets.shape: antipodal offsets need "
            "starts.shape: circle (the antipode is taken on the start circle)");
  EXPECT_EQ(scene_error_of(generated_crowd("  followers:\n"
                                           "    count: 16\n"
                                           "    offsets: {shape: crossing}\n"
                                           "    starts: {shape: circle, radius: 3}\n")),
            "bad.yaml:6:22: generate.followers.offsets.shape: crossing offsets need "
            "starts.shape: squads");
  EXPECT_EQ(scene_error_of(generated_crowd("  followers:\n"
                                           "    count: 16\n"
                                           "    offsets: {shape: permutation}\n"
                                           "    starts: {shape: jittered_offsets, jitter: 0.1}\n")),
            "bad.yaml:6:22: generate.followers.offsets.shape: offsets derived from the starts "
            "cannot be used with jittered_offsets starts, which are derived from the offsets");
  EXPECT_EQ(scene_error_of(generated_crowd("  followers:\n"
                                           "    count: 16\n"
                                           "    offsets: {shape: antipodal, spacing: 1}\n"
                                           "    starts: {shape: circle, radius: 3}\n")),
            "bad.yaml:6:42: generate.followers.offsets.spacing: antipodal offsets have no "
            "spacing: their targets come from the starts");
  EXPECT_TRUE(
      testing::contains(scene_error_of(generated_crowd("  followers:\n"
                                                       "    count: 32\n"
                                                       "    offsets: {shape: crossing}\n"
                                                       "    starts: {shape: squads, spacing: 0.6, "
                                                       "distance: 2}\n")),
                        "bad.yaml:7:53: generate.followers.starts.distance: distance = 2 is too "
                        "small for squads of 16 and 16 followers at spacing 0.6: they would come "
                        "closer than spacing at the start or after crossing; distance must be at "
                        "least 2.4"))
      << "squads too close";
  const std::string circle =
      "    offsets: {shape: antipodal}\n"
      "    starts: {shape: circle, radius: 3}\n";
  EXPECT_EQ(scene_error_of(generated_crowd(
                "  followers:\n    count: 16\n    radius: [0.15, 0.05]\n" + circle)),
            "bad.yaml:6:13: generate.followers.radius: the range is inverted: expected "
            "[smallest, largest] with smallest <= largest");
  EXPECT_EQ(scene_error_of(
                generated_crowd("  followers:\n    count: 16\n    radius: [0, 0.1]\n" + circle)),
            "bad.yaml:6:14: generate.followers.radius[0]: expected a number > 0, got '0'");
  EXPECT_EQ(scene_error_of(
                generated_crowd("  followers:\n    count: 16\n    radius: [0.1, -1]\n" + circle)),
            "bad.yaml:6:19: generate.followers.radius[1]: expected a number > 0, got '-1'");
  EXPECT_EQ(
      scene_error_of(generated_crowd("  followers:\n    count: 16\n    radius: [0.1]\n" + circle)),
      "bad.yaml:6:13: generate.followers.radius: expected a radius or a range [smallest, "
      "largest] of 2 numbers");
  EXPECT_EQ(scene_error_of(generated_crowd("  followers:\n    count: 4\n" + circle +
                                           "  starts: {shape: circle, radius: 3}\n")),
            "bad.yaml:8:11: generate.starts: only for explicitly listed followers; generated "
            "followers take theirs from generate.followers.starts");
  EXPECT_EQ(
      scene_error_of(generated_crowd("  followers:\n    count: 4\n    offsets: {shape: grid}\n"
                                     "    starts: {shape: circle, radius: 3}\n")),
      "bad.yaml:6:14: generate.followers.offsets.spacing: missing required key 'spacing'");
}

const char* const kListed = R"(time: {dt: 0.01, duration: 1}
leader: {input: ["0", "0"]}
generate:
  seed: 3
  starts: {shape: random_box, size: [2, 2], min_spacing: 0.25}
followers:
  - {offset: [1, 0]}
  - {offset: [-1, 0]}
graph: {type: chain}
)";

std::string listed(const std::string& from, const std::string& to) {
  std::string text = kListed;
  text.replace(text.find(from), from.size(), to);
  return text;
}

TEST(CrowdErrors, GeneratedStartsOfListedFollowersRefuseAStartGivenTwiceAndBadLayouts) {
  EXPECT_EQ(scene_error_of(listed("[-1, 0]}", "[-1, 0], start: [0.5, 0.5]}")),
            "bad.yaml:8:30: followers[1].start: given twice: here and by generate.starts; remove "
            "one of them");
  EXPECT_EQ(scene_error_of(kListed), "no error");
  EXPECT_EQ(scene_error_of(listed("[-1, 0]}", "[-1, 0], radius: 0.15}")),
            "bad.yaml:5:11: generate.starts: min_spacing = 0.250000 must exceed 2 x the largest "
            "radius = 0.300000");
  EXPECT_EQ(scene_error_of(listed("random_box, size: [2, 2], min_spacing: 0.25",
                                  "jittered_offsets, jitter: 0.1")),
            "bad.yaml:5:19: generate.starts.shape: jittered_offsets needs generated offsets; for "
            "listed followers use random_box, jittered_grid, circle or squads");
  EXPECT_EQ(
      scene_error_of(listed("random_box, size: [2, 2], min_spacing: 0.25", "circle, radius: 0.09")),
      "bad.yaml:5:35: generate.starts.radius: radius = 0.09 is too small for 2 followers: "
      "neighbours on the circle are 2 radius sin(pi/N) = 0.18 apart, not more than r_i + "
      "r_j = 0.2 (followers 1 and 2), so they would start overlapping; radius must exceed "
      "0.1");
  // Every layout is checked exactly with the actual radii: on this circle neighbours are apart,
  // but the two large followers across it overlap.
  const std::string four =
      "followers:\n  - {offset: [1, 0], radius: 0.3}\n"
      "  - {offset: [-1, 0], radius: 0.01}\n"
      "  - {offset: [0, 1], radius: 0.3}\n"
      "  - {offset: [0, -1], radius: 0.01}\n";
  const std::string on_circle =
      listed("random_box, size: [2, 2], min_spacing: 0.25", "circle, radius: 0.25");
  EXPECT_TRUE(
      testing::contains(scene_error_of(on_circle.substr(0, on_circle.find("followers:")) + four +
                                       "graph: {type: chain}\n"),
                        "bad.yaml:5:11: generate.starts: followers 1 and 3 (1-based) would start "
                        "overlapping: distance 0.5 <= r_i + r_j = 0.6"));
  // Without generate.starts a listed follower still needs its start.
  EXPECT_EQ(scene_error_of(listed("generate:\n  seed: 3\n  starts: {shape: random_box, size: [2, "
                                  "2], min_spacing: 0.25}\n",
                                  "")),
            "bad.yaml:4:5: followers[0].start: missing required key 'start'");
}

TEST(CrowdScenes, ShippedCrowdScenesLoadAndPassTheCheck) {
  const struct {
    const char* name;
    int count;
  } scenes[] = {{"crowd-antipodal", 16},
                {"crowd-crossing", 32},
                {"crowd-noisy", 16},
                {"crowd-permutation", 100},
                {"paper-random-starts", 4}};
  for (const auto& s : scenes) {
    SCOPED_TRACE(s.name);
    const Model m = testing::scene(s.name);
    EXPECT_EQ(m.follower_count(), s.count);
    EXPECT_EQ(m.graph.edges().size(), static_cast<std::size_t>(s.count));
    EXPECT_TRUE(m.graph.unreachable_from_leader().empty());
    for (const Finding& f : check_model(m)) {
      EXPECT_NE(f.severity, Severity::error) << f.code << ": " << f.message;
    }
  }
  // N and the seed are --set keys; the crowd graphs are stars.
  const Model n8 = testing::scene("crowd-antipodal", {{"generate.followers.count", "8"}});
  ASSERT_EQ(n8.follower_count(), 8);
  for (const Edge& e : n8.graph.edges()) EXPECT_EQ(e.sender, kLeader);
  const Model a = testing::scene("crowd-permutation");
  const Model b = testing::scene("crowd-permutation", {{"generate.seed", "2"}});
  bool differs = false;
  for (int i = 0; i < a.follower_count(); ++i)
    differs = differs || a.followers[i].offset != b.followers[i].offset;
  EXPECT_TRUE(differs);
  // Past the circle's capacity the error names the key to change.
  try {
    testing::scene("crowd-antipodal", {{"generate.followers.count", "64"}});
    FAIL() << "expected a SceneError";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.path(), "generate.followers.starts.radius") << e.what();
  }
}

}  // namespace
}  // namespace ptnsb
