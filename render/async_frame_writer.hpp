#pragma once
/// Renders and writes frames on a worker thread, so the simulation thread only copies data.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "ptnsb/render/camera.hpp"
#include "ptnsb/render/frame.hpp"
#include "ptnsb/render/render_options.hpp"

namespace ptnsb::render {

/// Threading design
/// ----------------
/// The simulation thread calls submit() with a FrameRequest (its copied positions, trail points
/// and contacts). Requests go into a queue of at most options.queue_bytes; submit() blocks only
/// while it is full, so memory stays bounded, and otherwise the simulation runs at its own speed
/// while the frames are drawn beside it (the run's loop is not slowed by drawing).
///
/// ONE render thread owns the OSMesa context (a GL context is bound to one thread): it creates
/// the context at start (the constructor waits for that and rethrows its failure), then for each
/// request keeps the trail history, builds the mesh, draws, and hands a copy of the image to the
/// video thread (a queue of two images: the video needs frames in order), which converts it and
/// writes it `video_repeat` times to ffmpeg's pipe while the next frame is drawn, and, for PNGs,
/// to a second bounded queue served by options.png_threads encoder threads (PNG files are
/// independent, so they may be finished in any order; each is complete under its final name).
///
/// The first error of any thread is kept; after it, requests are dropped (the simulation is
/// never affected) and finish() reports it. close() takes no more requests and returns at once;
/// finish() closes, drains every queue, joins every thread and finalizes the MP4. The destructor
/// without finish() discards pending frames and removes a partial video.
/// The camera of a frame: `fixed` in CameraMode::fit; in follow mode one centred on the formation
/// (the leader plus the mean offset) whose zoom depends on the scene only.
Camera camera_for(const FrameScene& scene, const FrameState& state, const RenderOptions& options,
                  const Camera& fixed);

class AsyncFrameWriter {
 public:
  /// `fixed_camera` is used in CameraMode::fit. Throws RenderError if the context, the frame
  /// directory or ffmpeg cannot be set up.
  AsyncFrameWriter(FrameScene scene, RenderOptions options, Camera fixed_camera);
  ~AsyncFrameWriter();
  AsyncFrameWriter(const AsyncFrameWriter&) = delete;
  AsyncFrameWriter& operator=(const AsyncFrameWriter&) = delete;

  /// Queues a frame; blocks while the queue is full. Dropped after an error or close().
  void submit(FrameRequest request);
  /// Takes no more frames; the queued ones are still drawn and written. Does not wait.
  void close();
  /// Drains, joins and finalizes. Returns the first error ("" if none). Idempotent.
  std::string finish();
  /// The first error so far ("" if none).
  std::string error() const;
  /// Frames fully written (PNG and/or video) so far.
  long frames_written() const;
  /// The OpenGL context in use (see OffscreenContext::description).
  std::string context_description() const;

 private:
  struct Shared;
  std::shared_ptr<Shared> shared_;
  std::thread render_thread_;
  std::thread video_thread_;
  std::vector<std::thread> png_threads_;
  bool closed_ = false;
  bool finished_ = false;
  std::string final_error_;
};

}  // namespace ptnsb::render
