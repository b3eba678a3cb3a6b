// The timeline's tick labels (render/text_overlay.hpp): readable for any T against the duration.
#include <gtest/gtest.h>

#include <vector>

#include "text_overlay.hpp"

namespace ptnsb::render {
namespace {

// Tick positions as build_overlay places them: t0 + lT on a bar from x0 to x1 over the duration.
std::vector<double> ticks(double T, double duration, double x0 = 100, double x1 = 1150) {
  std::vector<double> x;
  for (int l = 1; l <= 3 && l * T <= duration; ++l) x.push_back(x0 + (x1 - x0) * l * T / duration);
  return x;
}

void expect_apart(const std::vector<TimelineLabel>& labels, double scale) {
  for (std::size_t k = 1; k < labels.size(); ++k) {
    EXPECT_GE(labels[k].x, labels[k - 1].x + text_width(labels[k - 1].text, scale))
        << "'" << labels[k - 1].text << "' overlaps '" << labels[k].text << "'";
  }
}

TEST(TimelineLabels, FullNamesWhereTheyFit) {
  const double scale = 2;                                   // 720 rows
  const auto labels = timeline_labels(ticks(1, 6), scale);  // the paper: T = 1 s, 6 s
  ASSERT_EQ(labels.size(), 3u);
  EXPECT_EQ(labels[0].text, "t0+T");
  EXPECT_EQ(labels[2].text, "t0+3T");
  expect_apart(labels, scale);
}

TEST(TimelineLabels, ShortNamesThenOneLabelAsTheTicksCrowd) {
  const double scale = 2;
  // T = 1 s of a 30 s run (pillars-1k): the full names would overlap.
  const auto shorter = timeline_labels(ticks(1, 30), scale);
  ASSERT_EQ(shorter.size(), 3u);
  EXPECT_EQ(shorter[1].text, "2T");
  expect_apart(shorter, scale);
  // T = 1 s of a 300 s run: one label for the three ticks.
  const auto one = timeline_labels(ticks(1, 300), scale);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].text, "t0+T, 2T, 3T");
  // Only the ticks inside the run are named.
  EXPECT_EQ(timeline_labels(ticks(2.5, 6), scale).size(), 2u);
  EXPECT_TRUE(timeline_labels({}, scale).empty());
}

}  // namespace
}  // namespace ptnsb::render
