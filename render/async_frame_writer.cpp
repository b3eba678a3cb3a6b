#include "async_frame_writer.hpp"

#include <atomic>
#include <exception>
#include <future>
#include <memory>
#include <optional>

#include "ptnsb/render/frame_geometry.hpp"
#include "ptnsb/render/offscreen_context.hpp"
#include "ptnsb/render/png_sequence_writer.hpp"
#include "ptnsb/render/render_error.hpp"
#include "ptnsb/render/video_encoder.hpp"
#include "text_overlay.hpp"

namespace ptnsb::render {

namespace {

/// An image waiting for a PNG encoder thread.
struct PngJob {
  long index = 0;
  std::shared_ptr<const std::vector<std::uint8_t>> pixels;
};

/// An image waiting for the video thread, which writes it `repeat` times.
struct VideoJob {
  int repeat = 0;
  std::shared_ptr<const std::vector<std::uint8_t>> pixels;
};

/// Drawn images the video thread may hold besides the one it encodes: two let the next frame be
/// drawn while one is converted and piped, and keep the memory to a few images.
constexpr std::size_t kVideoQueueCapacity = 2;

// A FIFO of at most `capacity` jobs between threads (the video's and the PNG writers'): push waits
// while it is full, pop while it is empty and open, and pop gives nothing once it is closed and
// drained, which ends the consumer's loop.
template <typename Job>
class BoundedQueue {
 public:
  explicit BoundedQueue(std::size_t capacity) : capacity_(capacity) {}

  /// Before the consumers start.
  void set_capacity(std::size_t capacity) {
    std::lock_guard lock(mutex_);
    capacity_ = capacity;
  }

  void push(Job job) {
    std::unique_lock lock(mutex_);
    not_full_.wait(lock, [&] { return queue_.size() < capacity_; });
    queue_.push_back(std::move(job));
    not_empty_.notify_one();
  }

  std::optional<Job> pop() {
    std::unique_lock lock(mutex_);
    not_empty_.wait(lock, [&] { return closing_ || !queue_.empty(); });
    if (queue_.empty()) return std::nullopt;
    std::optional<Job> job(std::move(queue_.front()));
    queue_.pop_front();
    not_full_.notify_one();
    return job;
  }

  void close() {
    {
      std::lock_guard lock(mutex_);
      closing_ = true;
    }
    not_empty_.notify_all();
  }

 private:
  std::mutex mutex_;  // guards queue_, capacity_, closing_
  std::condition_variable not_full_, not_empty_;
  std::deque<Job> queue_;
  std::size_t capacity_;
  bool closing_ = false;
};

/// Images recycled between frames: a new 1280x720 image each frame would cost ~900 page faults.
/// Each image taken from it goes back to it when the last thread (video, PNG encoders) is done.
class ImagePool : public std::enable_shared_from_this<ImagePool> {
 public:
  std::shared_ptr<const std::vector<std::uint8_t>> copy(const std::uint8_t* pixels,
                                                        std::size_t bytes) {
    std::unique_ptr<std::vector<std::uint8_t>> image;
    {
      std::lock_guard lock(mutex_);
      if (!free_.empty()) {
        image = std::move(free_.back());
        free_.pop_back();
      }
    }
    if (!image) image = std::make_unique<std::vector<std::uint8_t>>();
    image->assign(pixels, pixels + bytes);
    return {image.release(), [pool = shared_from_this()](std::vector<std::uint8_t>* done) {
              std::lock_guard lock(pool->mutex_);
              pool->free_.emplace_back(done);
            }};
  }

 private:
  std::mutex mutex_;
  std::vector<std::unique_ptr<std::vector<std::uint8_t>>> free_;
};

/// The memory a queued request holds, for the queue's budget.
std::size_t request_bytes(const FrameRequest& r) {
  return sizeof(FrameRequest) + r.state.positions.size() * sizeof(Vec2) +
         r.state.headings.size() * sizeof(double) + r.new_contact_points.size() * sizeof(Vec2) +
         r.new_trail_points.size() * sizeof(TrailPoint);
}

}  // namespace

Camera camera_for(const FrameScene& scene, const FrameState& state, const RenderOptions& options,
                  const Camera& fixed) {
  if (options.camera == CameraMode::fit) return fixed;
  // Follow: centre on the formation (leader + mean offset), zoom fixed by the formation's size.
  Vec2 mean(0, 0);
  for (const Vec2& offset : scene.offsets) mean += offset;
  if (!scene.offsets.empty()) mean /= static_cast<double>(scene.offsets.size());
  double span = options.follow_span;
  if (span <= 0) {
    double extent = 0;
    for (const Vec2& offset : scene.offsets) extent = std::max(extent, (offset - mean).norm());
    double radius = 0;
    for (double r : scene.radii) radius = std::max(radius, r);
    span = 3 * 2 * (extent + radius + scene.activation_radius);
  }
  return Camera::centred(state.leader + mean, span, options.width, options.height);
}

struct AsyncFrameWriter::Shared {
  FrameScene scene;
  RenderOptions options;
  Camera fixed_camera;

  std::mutex mutex;  // guards queue, queued_bytes, closing, aborting
  std::condition_variable queue_not_full, queue_not_empty;
  std::deque<FrameRequest> queue;
  std::size_t queued_bytes = 0;
  bool closing = false, aborting = false;

  BoundedQueue<VideoJob> video_queue{kVideoQueueCapacity};
  BoundedQueue<PngJob> png_queue{4};  // 2 per PNG thread, set before they start

  std::shared_ptr<ImagePool> images = std::make_shared<ImagePool>();
  std::unique_ptr<PngSequenceWriter> png;
  std::unique_ptr<VideoEncoder> video;  // used by the video thread only

  std::atomic<long> frames_written{0};
  std::atomic<bool> failed{false};
  mutable std::mutex error_mutex;
  std::string error;
  std::string description;  // written before the constructor returns

  void fail(const std::string& message) {
    std::lock_guard lock(error_mutex);
    if (error.empty()) error = message;
    failed = true;
  }

  void push_png(PngJob job) { png_queue.push(std::move(job)); }

  void png_loop() {
    while (std::optional<PngJob> next = png_queue.pop()) {
      const PngJob& job = *next;
      if (failed) continue;
      try {
        png->write(job.index, job.pixels->data());
        ++frames_written;
      } catch (const std::exception& e) {
        fail(e.what());
      }
    }
  }

  void push_video(VideoJob job) { video_queue.push(std::move(job)); }

  void close_video() { video_queue.close(); }

  // The video's own thread: the RGBA -> YUV conversion and the writes to ffmpeg's pipe (which
  // wait while ffmpeg encodes) overlap the drawing of the next frame.
  void video_loop() {
    while (std::optional<VideoJob> next = video_queue.pop()) {
      const VideoJob& job = *next;
      if (failed) continue;
      try {
        for (int r = 0; r < job.repeat; ++r) {
          video->write(job.pixels->data());
          if (!png) ++frames_written;
        }
      } catch (const std::exception& e) {
        fail(e.what());
      }
    }
    bool abort_now;
    {
      std::lock_guard lock(mutex);
      abort_now = aborting;
    }
    if (!failed && !abort_now) {
      try {
        video->finish();
      } catch (const std::exception& e) {
        fail(e.what());
      }
    }
    video.reset();  // without finish(): stops ffmpeg and removes the partial file
  }

  void render_loop(std::promise<void> started) {
    std::unique_ptr<OffscreenContext> context;
    try {
      context =
          std::make_unique<OffscreenContext>(options.width, options.height, options.msaa_samples);
      description = context->description();
      started.set_value();
    } catch (...) {
      started.set_exception(std::current_exception());
      return;
    }
    Trails trails;
    trails.followers.resize(static_cast<std::size_t>(scene.follower_count()));
    std::vector<Vec2> contact_points;
    Mesh mesh;
    // With multisampling the edges are already smooth; without, a fringe of ~1 pixel (more on
    // large images) smooths them.
    mesh.feather = context->samples() > 0 ? 0.0 : std::max(1.0, options.height / 720.0);
    const std::size_t image_bytes =
        static_cast<std::size_t>(options.width) * static_cast<std::size_t>(options.height) * 4;
    for (;;) {
      FrameRequest request;
      {
        std::unique_lock lock(mutex);
        queue_not_empty.wait(lock, [&] { return closing || aborting || !queue.empty(); });
        if (aborting || queue.empty()) break;
        request = std::move(queue.front());
        queue.pop_front();
        queued_bytes -= request_bytes(request);
        queue_not_full.notify_one();
      }
      if (failed) continue;  // keep draining so that submit() never blocks for ever
      try {
        const FrameState& state = request.state;
        contact_points.insert(contact_points.end(), request.new_contact_points.begin(),
                              request.new_contact_points.end());
        if (options.trail_seconds > 0) {
          for (const TrailPoint& p : request.new_trail_points) {
            if (p.agent == kLeader) {
              trails.leader.push_back({p.time, p.position});
            } else if (p.agent >= 0 && p.agent < scene.follower_count()) {
              trails.followers[static_cast<std::size_t>(p.agent)].push_back({p.time, p.position});
            }
          }
          // Keep one point older than the window so the faded tail reaches alpha 0.
          auto prune = [&](std::deque<Trails::Point>& line) {
            while (line.size() > 1 && line[1].time < state.time - options.trail_seconds)
              line.pop_front();
          };
          for (auto& line : trails.followers) prune(line);
          prune(trails.leader);
        }
        const Camera camera = camera_for(scene, state, options, fixed_camera);
        mesh.clear();
        if (options.show_axes) build_axes(camera, mesh);
        build_world_layer(scene, state, trails, contact_points, camera,
                          {.trail_seconds = options.trail_seconds,
                           .show_rings = options.show_activation_rings,
                           .show_edges = options.show_edges},
                          mesh);
        build_overlay(scene, state, camera, options.show_scale_bar, mesh);
        context->draw(mesh, kBackground);
        std::shared_ptr<const std::vector<std::uint8_t>> copy;
        if (png || (video && request.video_repeat > 0))
          copy = images->copy(context->pixels(), image_bytes);
        if (video && request.video_repeat > 0) push_video({request.video_repeat, copy});
        if (png) {
          for (int r = 0; r < request.repeat; ++r) push_png({request.first_index + r, copy});
        }
      } catch (const std::exception& e) {
        fail(e.what());
      }
    }
    context.reset();
  }
};

AsyncFrameWriter::AsyncFrameWriter(FrameScene scene, RenderOptions options, Camera fixed_camera)
    : shared_(std::make_shared<Shared>()) {
  Shared& s = *shared_;
  s.scene = std::move(scene);
  s.options = std::move(options);
  s.fixed_camera = fixed_camera;
  validate(s.options);
  if (s.options.png)
    s.png = std::make_unique<PngSequenceWriter>(s.options.out_dir / "frames", s.options.width,
                                                s.options.height, s.options.png_compression_level);
  if (s.options.video)
    s.video = std::make_unique<VideoEncoder>(
        VideoSettings{s.options.out_dir / s.options.video_file, s.options.width, s.options.height,
                      s.options.video_fps, s.options.video_preset, s.options.video_crf});
  if (s.png) {
    s.png_queue.set_capacity(static_cast<std::size_t>(2 * s.options.png_threads));
    for (int k = 0; k < s.options.png_threads; ++k)
      png_threads_.emplace_back([shared = shared_] { shared->png_loop(); });
  }
  std::promise<void> started;
  std::future<void> ready = started.get_future();
  render_thread_ = std::thread([shared = shared_, promise = std::move(started)]() mutable {
    shared->render_loop(std::move(promise));
  });
  try {
    ready.get();
  } catch (...) {
    render_thread_.join();
    s.png_queue.close();
    for (auto& t : png_threads_) t.join();
    s.video.reset();
    throw;
  }
  if (s.video) video_thread_ = std::thread([shared = shared_] { shared->video_loop(); });
}

AsyncFrameWriter::~AsyncFrameWriter() {
  if (finished_) return;
  {
    std::lock_guard lock(shared_->mutex);
    shared_->aborting = true;
  }
  shared_->queue_not_empty.notify_all();
  shared_->fail("render: recording abandoned before finish()");
  finish();
}

void AsyncFrameWriter::submit(FrameRequest request) {
  Shared& s = *shared_;
  if (s.failed || closed_) return;
  const std::size_t bytes = request_bytes(request);
  std::unique_lock lock(s.mutex);
  s.queue_not_full.wait(lock, [&] {
    return s.failed || s.queue.empty() || s.queued_bytes + bytes <= s.options.queue_bytes;
  });
  if (s.failed) return;
  s.queue.push_back(std::move(request));
  s.queued_bytes += bytes;
  s.queue_not_empty.notify_one();
}

void AsyncFrameWriter::close() {
  if (closed_) return;
  closed_ = true;
  Shared& s = *shared_;
  {
    std::lock_guard lock(s.mutex);
    s.closing = true;
  }
  s.queue_not_empty.notify_all();
}

std::string AsyncFrameWriter::finish() {
  if (finished_) return final_error_;
  finished_ = true;
  close();
  Shared& s = *shared_;
  if (render_thread_.joinable()) render_thread_.join();
  s.close_video();
  if (video_thread_.joinable()) video_thread_.join();
  s.png_queue.close();
  for (auto& t : png_threads_) t.join();
  final_error_ = error();
  return final_error_;
}

std::string AsyncFrameWriter::error() const {
  std::lock_guard lock(shared_->error_mutex);
  return shared_->error;
}

long AsyncFrameWriter::frames_written() const {
  return shared_->frames_written;
}

std::string AsyncFrameWriter::context_description() const {
  return shared_->description;
}

}  // namespace ptnsb::render
