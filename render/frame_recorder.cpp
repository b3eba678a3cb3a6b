#include "ptnsb/render/frame_recorder.hpp"

#include <algorithm>
#include <cmath>

#include "async_frame_writer.hpp"
#include "ptnsb/render/render_error.hpp"

namespace ptnsb::render {

FrameScene FrameRecorder::scene_from(const Model& model, const RenderOptions& options) {
  FrameScene scene;
  scene.title = options.title.empty() ? model.name : options.title;
  for (const Follower& f : model.followers) {
    scene.names.push_back(f.name.empty() ? std::to_string(scene.names.size() + 1) : f.name);
    scene.radii.push_back(f.radius);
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

Camera FrameRecorder::fit_camera(const Model& model, const RenderOptions& options) {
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
  // Leave room for the overlay panels: about a tenth of the height at the top and bottom.
  const double margin = options.margin_pixels + 0.1 * options.height;
  return Camera::fit(bounds, options.width, options.height, margin);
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
  camera_ = fit_camera(model, options_);
  writer_ = std::make_unique<AsyncFrameWriter>(scene_from(model, options_), options_, camera_);
}

FrameRecorder::~FrameRecorder() = default;

void FrameRecorder::take(const Snapshot& snapshot) {
  const State& state = snapshot.state;
  const long due = frames_due(state.time, t0_, options_.fps);
  if (due <= next_frame_) return;
  FrameRequest request;
  request.first_index = next_frame_;
  request.repeat = static_cast<int>(due - next_frame_);
  request.state.time = state.time;
  request.state.positions = state.position;
  // The renderer indexes positions by follower; a state of another size is the caller's bug,
  // but must not make the worker read out of bounds.
  request.state.positions.resize(snapshot.model.followers.size(), Vec2::Zero());
  request.state.leader = state.leader_position;
  double max_error = 0;
  const auto& followers = snapshot.model.followers;
  for (std::size_t i = 0; i < followers.size() && i < state.position.size(); ++i)
    max_error = std::max(max_error, formation_error(snapshot.model, state, static_cast<int>(i)));
  request.state.max_formation_error = max_error;
  request.state.contact_count = static_cast<long>(snapshot.contacts.size());
  for (std::size_t c = contacts_sent_; c < snapshot.contacts.size(); ++c)
    request.new_contact_points.push_back(snapshot.contacts[c].point);
  contacts_sent_ = snapshot.contacts.size();
  next_frame_ = due;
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
  end_error_ = writer_->finish();
}

std::string FrameRecorder::error() const {
  return ended_ ? end_error_ : writer_->error();
}

long FrameRecorder::frames_written() const {
  return writer_->frames_written();
}

std::string FrameRecorder::context_description() const {
  return writer_->context_description();
}

}  // namespace ptnsb::render
