// Renderer throughput on the paper-sized scene: four followers (offsets +-1, r = 0.1, R = 0.5),
// leader at 5 m/s on a circle of radius 15/pi ~ 4.8 m, 6 s at dt = 1 ms, 1280x720 at 30 fps
// (181 frames). Measures, as the median of --runs runs (default 3):
//   render  frames/s with no sink (draw + read back only),
//   png     frames/s written as PNG files,
//   mp4     frames/s encoded by ffmpeg (libx264),
// each from the first on_step to the end of on_end (so it includes the simulation-side copies
// and the final flush). Usage: ptnsb_render_bench [--runs N] [--out DIR] [--keep] [--msaa S]
// [--png-threads N] [--preset X] [--only render|png|mp4]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "ptnsb/render/frame_recorder.hpp"
#include "ptnsb/render/render_error.hpp"

namespace {

using ptnsb::Vec2;

ptnsb::Model bench_model() {
  ptnsb::Model model;
  model.name = "render benchmark";
  const Vec2 offsets[4] = {{1, 0}, {-1, 0}, {0, -1}, {0, 1}};
  const Vec2 starts[4] = {{0.5, 0.3}, {0, 0.3}, {0.4, -0.2}, {-0.3, -0.4}};
  for (int i = 0; i < 4; ++i) {
    ptnsb::Follower f;
    f.name = std::to_string(i + 1);
    f.offset = offsets[i];
    f.start = starts[i];
    f.radius = 0.1;
    model.followers.push_back(f);
  }
  model.params.R = 0.5;
  model.dt = 1e-3;
  model.duration = 6;
  return model;
}

Vec2 leader_at(double t) {
  const double radius = 15 / std::numbers::pi, w = std::numbers::pi / 3;
  return {radius * (1 - std::cos(w * t)), radius * std::sin(w * t)};
}

/// Seconds for one recorded run.
double run_once(const ptnsb::Model& model, ptnsb::render::RenderOptions options) {
  const long steps = std::lround(model.duration / model.dt);
  for (long k = 0; k <= steps; k += 100)
    options.leader_path.push_back(leader_at(static_cast<double>(k) * model.dt));
  std::vector<ptnsb::FollowerCommand> commands(4);
  std::vector<ptnsb::ContactEvent> contacts;
  ptnsb::State state;
  state.position.resize(4);
  state.estimate.resize(4);
  const auto start = std::chrono::steady_clock::now();
  ptnsb::render::FrameRecorder recorder(model, options);
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * model.dt;
    state.step = k;
    state.time = t;
    state.leader_position = leader_at(t);
    const double blend = 1 - std::exp(-2 * t);
    for (std::size_t i = 0; i < 4; ++i)
      state.position[i] = (1 - blend) * model.followers[i].start +
                          blend * (state.leader_position + model.followers[i].offset);
    const ptnsb::Snapshot snapshot{model, state, commands, Vec2(0, 0), contacts};
    if (k < steps)
      recorder.on_step(snapshot);
    else
      recorder.on_end(snapshot, ptnsb::RunEnd{});
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!recorder.error().empty()) throw ptnsb::render::RenderError(recorder.error());
  if (recorder.frames_taken() != 181)
    throw ptnsb::render::RenderError("benchmark: expected 181 frames, took " +
                                     std::to_string(recorder.frames_taken()));
  static bool described = false;
  if (!described) {
    std::printf("context: %s\n", recorder.context_description().c_str());
    described = true;
  }
  return seconds;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 3;
  bool keep = false;
  int msaa = ptnsb::render::RenderOptions{}.msaa_samples;
  int png_threads = ptnsb::render::RenderOptions{}.png_threads;
  std::string preset = ptnsb::render::RenderOptions{}.video_preset;
  std::string only;
  std::filesystem::path out = std::filesystem::temp_directory_path() / "ptnsb_render_bench";
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--runs") && a + 1 < argc)
      runs = std::max(1, std::atoi(argv[++a]));
    else if (!std::strcmp(argv[a], "--out") && a + 1 < argc)
      out = argv[++a];
    else if (!std::strcmp(argv[a], "--keep"))
      keep = true;
    else if (!std::strcmp(argv[a], "--msaa") && a + 1 < argc)
      msaa = std::atoi(argv[++a]);
    else if (!std::strcmp(argv[a], "--png-threads") && a + 1 < argc)
      png_threads = std::atoi(argv[++a]);
    else if (!std::strcmp(argv[a], "--preset") && a + 1 < argc)
      preset = argv[++a];
    else if (!std::strcmp(argv[a], "--only") && a + 1 < argc)
      only = argv[++a];
    else {
      std::fprintf(stderr,
                   "usage: %s [--runs N] [--out DIR] [--keep] [--msaa S] [--png-threads N] "
                   "[--preset X] [--only render|png|mp4]\n",
                   argv[0]);
      return 2;
    }
  }
  const ptnsb::Model model = bench_model();
  struct Case {
    const char* name;
    bool png, video;
  };
  const Case cases[] = {{"render", false, false}, {"png", true, false}, {"mp4", false, true}};
  try {
    for (const Case& c : cases) {
      if (!only.empty() && only != c.name) continue;
      ptnsb::render::RenderOptions options;
      options.msaa_samples = msaa;
      options.png_threads = png_threads;
      options.video_preset = preset;
      options.out_dir = out / c.name;
      options.png = c.png;
      options.video = c.video;
      std::vector<double> rates;
      for (int r = 0; r < runs; ++r) rates.push_back(181 / run_once(model, options));
      std::sort(rates.begin(), rates.end());
      std::printf("%-7s 1280x720: median %7.1f frames/s over %d runs (min %.1f, max %.1f)\n",
                  c.name, rates[rates.size() / 2], runs, rates.front(), rates.back());
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  if (!keep) std::filesystem::remove_all(out);
  return 0;
}
