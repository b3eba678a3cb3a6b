#include "ptnsb/render/frame_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "async_frame_writer.hpp"
#include "ptnsb/render/render_error.hpp"
#include "text_overlay.hpp"

namespace ptnsb::render {

FrameScene FrameRecorder::scene_from(const Model& model, const RenderOptions& options) {
  FrameScene scene;
  scene.way_follower = options.way_follower;
  scene.title = options.title.empty() ? model.name : options.title;
  for (const Follower& f : model.followers) {
    scene.names.push_back(f.name.empty() ? std::to_string(scene.names.size() + 1) : f.name);
    scene.radii.push_back(f.radius);
    scene.lookaheads.push_back(f.robot.turns() ? f.robot.lookahead : 0.0);
    scene.offsets.push_back(f.offset);
  }
  scene.edges = options.edges ? *options.edges : model.graph.edges();
  scene.activation_radius = model.params.R;
  scene.t0 = model.params.t0;
  scene.T = model.params.T;
  scene.duration = model.duration;
  scene.obstacles = model.obstacles;
  return scene;
}

namespace {

// The margin of the fit camera: room for the timeline and the overlay panels, about a tenth of
// the height at the top and bottom.
double fit_margin(const RenderOptions& options) {
  return options.margin_pixels + 0.1 * options.height;
}

}  // namespace

Bounds FrameRecorder::fit_bounds(const Model& model, const RenderOptions& options) {
  Bounds bounds;
  double reach = model.params.R;  // rings of radius R are drawn around followers
  for (const Follower& f : model.followers) reach = std::max(reach, f.radius);
  bounds.add(model.leader_start);
  for (const Obstacle& o : model.obstacles) {
    const Box box = bounding_box(o);
    bounds.add(box.min);
    bounds.add(box.max);
  }
  for (const Follower& f : model.followers) {
    bounds.add(f.start, reach);
    bounds.add(model.leader_start + f.offset, reach);
  }
  for (const Vec2& p : options.leader_path) {
    bounds.add(p);
    for (const Follower& f : model.followers) bounds.add(p + f.offset, reach);
  }
  for (const Vec2& p : options.extra_points) bounds.add(p);
  return bounds;
}

Camera FrameRecorder::fit_camera(const Model& model, const RenderOptions& options) {
  return Camera::fit(fit_bounds(model, options), options.width, options.height,
                     fit_margin(options));
}

FrameRecorder::FrameRecorder(const Model& model, RenderOptions options)
    : options_(std::move(options)), t0_(model.params.t0) {
  validate(options_);
  for (const Edge& e : options_.edges ? *options_.edges : model.graph.edges())
    if (e.receiver < 0 || e.receiver >= model.follower_count() || e.sender < kLeader ||
        e.sender >= model.follower_count())
      throw RenderError("render: edge " + std::to_string(e.sender) + " -> " +
                        std::to_string(e.receiver) + " names a follower outside 0.." +
                        std::to_string(model.follower_count() - 1) + " (sender -1 = leader)");
  if (options_.way_follower < -1 || options_.way_follower >= model.follower_count())
    throw RenderError("render: way_follower must be a follower, 0.." +
                      std::to_string(model.follower_count() - 1) + ", or -1 for none, got " +
                      std::to_string(options_.way_follower));
  camera_ = fit_camera(model, options_);
  FrameScene scene = scene_from(model, options_);
  // The info panel and the legend clear of the scene: in the corners, or down the left side with
  // the scene beside them.
  if (options_.camera == CameraMode::fit) {
    const PanelPlacement panels =
        place_panels(scene, fit_bounds(model, options_), camera_, fit_margin(options_));
    camera_ = panels.camera;
    scene.panels_in_column = panels.column;
  }
  // Half a pixel at the scale the frames are drawn (the follow camera's zoom is fixed too).
  const double scale = options_.camera == CameraMode::fit
                           ? camera_.scale
                           : camera_for(scene, FrameState{}, options_, camera_).scale;
  trail_step_ = 0.5 / scale;
  last_trail_point_.assign(model.followers.size() + 1,
                           Vec2::Constant(std::numeric_limits<double>::quiet_NaN()));
  writer_ = std::make_unique<AsyncFrameWriter>(std::move(scene), options_, camera_);
}

FrameRecorder::~FrameRecorder() = default;

void FrameRecorder::add_trail_point(int agent, double time, const Vec2& position) {
  Vec2& last = last_trail_point_[agent == kLeader ? last_trail_point_.size() - 1
                                                  : static_cast<std::size_t>(agent)];
  // The first point, and each one half a pixel or more from the last kept (NaN compares false).
  if (!((position - last).squaredNorm() < trail_step_ * trail_step_)) {
    pending_trail_.push_back({agent, time, position});
    last = position;
  }
}

void FrameRecorder::take(const Snapshot& snapshot) {
  const State& state = snapshot.state;
  if (options_.trail_seconds > 0) {
    const std::size_t n = std::min(state.position.size(), last_trail_point_.size() - 1);
    const auto& followers = snapshot.model.followers;
    for (std::size_t i = 0; i < n; ++i) {
      // A robot that turns leaves the trail of its body, p_i, which is what is seen to move; the
      // controlled point q_i swings about it as it turns.
      const bool turns =
          i < followers.size() && followers[i].robot.turns() && i < state.heading.size();
      add_trail_point(
          static_cast<int>(i), state.time,
          turns ? body_position(snapshot.model, state, static_cast<int>(i)) : state.position[i]);
    }
    add_trail_point(kLeader, state.time, state.leader_position);
  }
  // PNGs on fps; a recorder with no output at all still takes its frames on fps.
  const bool on_fps = options_.png || !options_.video;
  const long png_due = on_fps ? frames_due(state.time, t0_, options_.fps) : 0;
  const long video_due = options_.video ? frames_due(state.time, t0_, options_.video_fps) : 0;
  if (png_due <= next_frame_ && video_due <= next_video_frame_) return;
  FrameRequest request;
  request.first_index = next_frame_;
  request.repeat = static_cast<int>(std::max(0L, png_due - next_frame_));
  request.video_repeat = static_cast<int>(std::max(0L, video_due - next_video_frame_));
  request.new_trail_points = std::move(pending_trail_);
  pending_trail_.clear();
  request.state.time = state.time;
  request.state.positions = state.position;
  // The renderer indexes positions by follower; a state of another size is the caller's bug,
  // but must not make the worker read out of bounds.
  request.state.positions.resize(snapshot.model.followers.size(), Vec2::Zero());
  // Headings only matter for robots that turn; a point robot's (0, or none at all in a state made
  // by hand) is padded alike.
  request.state.headings = state.heading;
  request.state.headings.resize(snapshot.model.followers.size(), 0.0);
  request.state.leader = state.leader_position;
  if (state.offset.size() == snapshot.model.followers.size()) request.state.offsets = state.offset;
  double max_error = 0;
  const auto& followers = snapshot.model.followers;
  for (std::size_t i = 0; i < followers.size() && i < state.position.size(); ++i)
    max_error = std::max(max_error, formation_error(snapshot.model, state, static_cast<int>(i)));
  request.state.max_formation_error = max_error;
  request.state.contact_count = static_cast<long>(snapshot.contacts.size());
  if (options_.way_follower >= 0) {
    const std::span<const Vec2> way =
        way_ahead(snapshot, static_cast<std::size_t>(options_.way_follower));
    request.state.way_follower = options_.way_follower;
    request.state.way.assign(way.begin(), way.end());
  }
  for (std::size_t c = contacts_sent_; c < snapshot.contacts.size(); ++c)
    request.new_contact_points.push_back(snapshot.contacts[c].point);
  contacts_sent_ = snapshot.contacts.size();
  next_frame_ = std::max(next_frame_, png_due);
  next_video_frame_ = std::max(next_video_frame_, video_due);
  writer_->submit(std::move(request));
}

std::string FrameRecorder::on_step(const Snapshot& snapshot) {
  if (!ended_) take(snapshot);
  if (options_.stop_run_on_error) return writer_->error();
  return {};
}

void FrameRecorder::on_end(const Snapshot& final_snapshot, const RunEnd& /*end*/) {
  if (ended_) return;
  take(final_snapshot);
  ended_ = true;
  if (options_.finish_on_end) {
    finish();
  } else {
    writer_->close();
  }
}

std::string FrameRecorder::finish() {
  if (!finished_) {
    ended_ = true;
    finished_ = true;
    end_error_ = writer_->finish();
  }
  return end_error_;
}

std::string FrameRecorder::error() const {
  return finished_ ? end_error_ : writer_->error();
}

long FrameRecorder::frames_written() const {
  return writer_->frames_written();
}

std::string FrameRecorder::context_description() const {
  return writer_->context_description();
}

}  // namespace ptnsb::render
