#pragma once
/// Writes frames as DIR/frame_000000.png, DIR/frame_000001.png, ...
#include <cstdint>
#include <filesystem>

namespace ptnsb::render {

/// Encodes opaque RGBA images (row 0 on top) as 8-bit RGB PNGs with stb_image_write (zlib as its
/// deflate, `compression_level` 1..9, Sub filter). Each file is written as name.tmp
/// and renamed into place, so a crash never leaves a half-written frame under its final name.
/// Thread-safe: write() may be called from several threads for different frames.
class PngSequenceWriter {
 public:
  /// Creates `directory` if needed and removes frame_*.png left there by an earlier recording
  /// (so that the directory never mixes two runs). Throws RenderError if it cannot.
  PngSequenceWriter(std::filesystem::path directory, int width, int height, int compression_level);
  /// Throws RenderError if the file cannot be written.
  void write(long index, const std::uint8_t* rgba) const;
  std::filesystem::path path_of(long index) const;
  const std::filesystem::path& directory() const { return directory_; }

 private:
  std::filesystem::path directory_;
  int width_, height_;
};

}  // namespace ptnsb::render
