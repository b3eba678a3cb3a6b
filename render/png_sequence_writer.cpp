#include "ptnsb/render/png_sequence_writer.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <system_error>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#include <stb_image_write.h>  // implementation in libstb (Debian libstb-dev)
#pragma GCC diagnostic pop

#include "ptnsb/render/render_error.hpp"

namespace ptnsb::render {

PngSequenceWriter::PngSequenceWriter(std::filesystem::path directory, int width, int height,
                                     int compression_level)
    : directory_(std::move(directory)), width_(width), height_(height) {
  std::error_code ec;
  std::filesystem::create_directories(directory_, ec);
  if (ec)
    throw RenderError("render: cannot create frame directory " + directory_.string() + ": " +
                      ec.message());
  for (const auto& entry : std::filesystem::directory_iterator(directory_, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("frame_", 0) == 0 &&
        (entry.path().extension() == ".png" || entry.path().extension() == ".tmp"))
      std::filesystem::remove(entry.path(), ec);
  }
  // stb keeps the level in a global; every writer of a process uses the same setting.
  stbi_write_png_compression_level = compression_level;
}

std::filesystem::path PngSequenceWriter::path_of(long index) const {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06ld.png", index);
  return directory_ / name;
}

void PngSequenceWriter::write(long index, const std::uint8_t* rgba) const {
  const std::filesystem::path final_path = path_of(index);
  std::filesystem::path temporary = final_path;
  temporary += ".tmp";
  if (!stbi_write_png(temporary.c_str(), width_, height_, 4, rgba, width_ * 4)) {
    const std::string reason = std::strerror(errno);
    std::error_code ec;
    std::filesystem::remove(temporary, ec);
    throw RenderError("render: cannot write " + temporary.string() + " (" + reason + ")");
  }
  std::error_code ec;
  std::filesystem::rename(temporary, final_path, ec);
  if (ec)
    throw RenderError("render: cannot rename " + temporary.string() + " to " +
                      final_path.string() + ": " + ec.message());
}

}  // namespace ptnsb::render
