#pragma once
/// When a recording takes its frames: on simulated time, at t0 + k / fps.
namespace ptnsb::render {

/// Frames whose time t0 + k / fps is <= `time` (k = 0, 1, ...), with a tolerance of 1e-6 frame
/// periods so that a step time like 0.1 + 1e-17 still takes the frame at 0.1; 0 before t0.
long frames_due(double time, double t0, double fps);

/// Number of frames of a run of `duration` simulated seconds at `fps`: frames are taken at
/// t0 + k / fps for k = 0, 1, ..., floor(duration * fps), i.e. the frame at t0 and the frame at
/// t0 + duration are both included: floor(duration * fps) + 1 frames (181 for 6 s at 30 fps; the
/// video then lasts 181 / 30 s, one frame period longer than the run).
long expected_frame_count(double duration, double fps);

}  // namespace ptnsb::render
