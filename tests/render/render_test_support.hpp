#pragma once
/// Synthetic models, states and snapshots for the renderer tests (no Box2D, no core library).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <unistd.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#include <stb_image.h>
#pragma GCC diagnostic pop

#include "ptnsb/model/model.hpp"
#include "ptnsb/model/state.hpp"
#include "ptnsb/render/frame_recorder.hpp"
#include "ptnsb/render/palette.hpp"
#include "ptnsb/sim/snapshot.hpp"

namespace ptnsb::render::testing {

/// The paper's sizes: four followers with offsets (1,0), (-1,0), (0,-1), (0,1), r = 0.1, R = 0.5.
inline Model paper_like_model(double duration) {
  Model model;
  model.name = "synthetic";
  model.params.t0 = 0;
  model.params.T = 1;
  model.params.R = 0.5;
  const Vec2 offsets[4] = {{1, 0}, {-1, 0}, {0, -1}, {0, 1}};
  const Vec2 starts[4] = {{0.5, 0.3}, {0, 0.3}, {0.4, -0.2}, {-0.3, -0.4}};
  for (int i = 0; i < 4; ++i) {
    Follower f;
    f.name = std::to_string(i + 1);
    f.offset = offsets[i];
    f.start = starts[i];
    f.radius = 0.1;
    model.followers.push_back(f);
  }
  model.leader_start = Vec2(0, 0);
  model.dt = 1e-3;
  model.duration = duration;
  return model;
}

/// The paper's leader: speed 5 m/s on a circle of radius 15 / pi (~4.8 m) starting at the origin.
inline Vec2 leader_at(double t) {
  const double radius = 15 / std::numbers::pi;
  const double w = std::numbers::pi / 3;
  return {radius * (1 - std::cos(w * t)), radius * std::sin(w * t)};
}

/// Followers approach their targets exponentially from their starts.
inline State state_at(const Model& model, double t) {
  State state;
  state.time = model.params.t0 + t;
  state.leader_position = leader_at(t);
  const double blend = 1 - std::exp(-2 * t);
  for (const Follower& f : model.followers) {
    const Vec2 target = state.leader_position + f.offset;
    state.position.push_back((1 - blend) * f.start + blend * target);
    state.estimate.push_back(state.leader_position);
  }
  state.conflict_latch.assign(model.followers.size(), 0);
  return state;
}

/// Drives `recorder` as the core's run loop does: on_step at t0 + k dt for k < steps, then
/// on_end with the state at t0 + steps dt.
inline void drive(Monitor& recorder, const Model& model, double dt, long steps,
                  const std::vector<ContactEvent>& contacts = {}) {
  std::vector<FollowerCommand> commands(model.followers.size());
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    State state = state_at(model, t);
    state.step = k;
    std::vector<ContactEvent> so_far;
    for (const ContactEvent& c : contacts)
      if (c.time <= state.time) so_far.push_back(c);
    const Snapshot snapshot{model, state, commands, Vec2(0, 0), so_far};
    if (k < steps) {
      EXPECT_EQ(recorder.on_step(snapshot), "");
    } else {
      RunEnd end;
      end.steps = steps;
      recorder.on_end(snapshot, end);
    }
  }
}

/// A fresh, empty directory of this test process under the temporary area: with the process id in
/// its name, so that two suites run at once (two build trees on one machine) never share one (a
/// fixed name let one remove the other's frames mid-write).
inline std::filesystem::path fresh_directory(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("ptnsb_render_tests_" + std::to_string(::getpid())) /
      (std::string(info->test_suite_name()) + "." + info->name() + "." + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// A decoded RGBA image.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
  Colour at(int x, int y) const {
    const std::size_t k = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                           static_cast<std::size_t>(x)) *
                          4;
    return {rgba[k], rgba[k + 1], rgba[k + 2], rgba[k + 3]};
  }
  /// The pixel whose square contains the pixel coordinates p (see Camera).
  Colour at(const Vec2& p) const {
    return at(static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y())));
  }
};

inline Image load_png(const std::filesystem::path& file) {
  Image image;
  int channels = 0;
  unsigned char* data = stbi_load(file.c_str(), &image.width, &image.height, &channels, 4);
  if (!data) {
    ADD_FAILURE() << "cannot decode " << file << ": " << stbi_failure_reason();
    return image;
  }
  image.rgba.assign(data, data + static_cast<std::size_t>(image.width) *
                                     static_cast<std::size_t>(image.height) * 4);
  stbi_image_free(data);
  return image;
}

inline std::string describe(Colour c) {
  return "(" + std::to_string(c.r) + "," + std::to_string(c.g) + "," + std::to_string(c.b) + "," +
         std::to_string(c.a) + ")";
}

}  // namespace ptnsb::render::testing
