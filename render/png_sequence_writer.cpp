#include "ptnsb/render/png_sequence_writer.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>

#include <zlib.h>

#include <cstdlib>
#include <vector>

namespace {

/// stb_image_write's own deflate is slow (~30-60 ms for a 1280x720 frame, whatever its level);
/// zlib at level 1 on Sub-filtered RGB rows takes ~9 ms. stb calls this through
/// STBIW_ZLIB_COMPRESS and frees the result with STBIW_FREE (free).
int g_zlib_level = 1;

unsigned char* zlib_compress(unsigned char* data, int data_length, int* out_length, int) {
  z_stream stream{};
  if (deflateInit2(&stream, g_zlib_level, Z_DEFLATED, 15, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    return nullptr;
  const uLong bound = deflateBound(&stream, static_cast<uLong>(data_length));
  auto* out = static_cast<unsigned char*>(std::malloc(bound));
  if (!out) {
    deflateEnd(&stream);
    return nullptr;
  }
  stream.next_in = data;
  stream.avail_in = static_cast<uInt>(data_length);
  stream.next_out = out;
  stream.avail_out = static_cast<uInt>(bound);
  const int status = deflate(&stream, Z_FINISH);
  *out_length = static_cast<int>(stream.total_out);
  deflateEnd(&stream);
  if (status != Z_STREAM_END) {
    std::free(out);
    return nullptr;
  }
  return out;
}

}  // namespace

// This translation unit's private copy of stb_image_write (static functions, so no clash with
// libstb), with zlib as its deflate.
#define STBIW_ZLIB_COMPRESS zlib_compress
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <stb_image_write.h>
#pragma GCC diagnostic pop

#include "ptnsb/base/atomic_file.hpp"
#include "ptnsb/base/output_directory.hpp"
#include "ptnsb/render/render_error.hpp"

namespace ptnsb::render {

PngSequenceWriter::PngSequenceWriter(std::filesystem::path directory, int width, int height,
                                     int compression_level)
    : directory_(std::move(directory)), width_(width), height_(height) {
  // A run folder may come from someone else (base/output_directory.hpp): a frames/ that is a
  // link is refused, and each frame is created new, never through a link planted at its name.
  try {
    ensure_output_directory(directory_, "render");
  } catch (const std::runtime_error& e) {
    throw RenderError(std::string("render: ") + e.what());
  }
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(directory_, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("frame_", 0) == 0 &&
        (entry.path().extension() == ".png" || entry.path().extension() == ".tmp"))
      std::filesystem::remove(entry.path(), ec);
  }
  // The level is a global of this file; every writer of a process uses the same setting.
  g_zlib_level = compression_level;
  // Sub filter on every row: the flat background becomes zeros, and no per-row filter search.
  stbi_write_force_png_filter = 1;
}

std::filesystem::path PngSequenceWriter::path_of(long index) const {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06ld.png", index);
  return directory_ / name;
}

void PngSequenceWriter::write(long index, const std::uint8_t* rgba) const {
  const std::filesystem::path final_path = path_of(index);
  const std::filesystem::path temporary = temporary_path(final_path);
  // The frames are opaque: write RGB (a quarter less data to deflate than RGBA).
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(width_) *
                                static_cast<std::size_t>(height_) * 3);
  for (std::size_t p = 0, q = 0; q < rgb.size(); p += 4, q += 3) {
    rgb[q] = rgba[p];
    rgb[q + 1] = rgba[p + 1];
    rgb[q + 2] = rgba[p + 2];
  }
  std::FILE* file = nullptr;
  try {
    file = ::fdopen(create_fresh_file(temporary), "wb");
  } catch (const std::runtime_error& e) {
    throw RenderError(std::string("render: ") + e.what());
  }
  const auto to_file = [](void* context, void* data, int size) {
    std::fwrite(data, 1, static_cast<std::size_t>(size), static_cast<std::FILE*>(context));
  };
  const bool encoded = file != nullptr && stbi_write_png_to_func(to_file, file, width_, height_, 3,
                                                                 rgb.data(), width_ * 3) != 0;
  const bool written = file != nullptr && std::ferror(file) == 0;
  const std::string reason = encoded ? std::strerror(errno) : "the PNG encoder failed";
  if (file == nullptr || std::fclose(file) != 0 || !encoded || !written) {
    std::error_code ec;
    std::filesystem::remove(temporary, ec);
    throw RenderError("render: cannot write " + temporary.string() + " (" + reason + ")");
  }
  if (const std::string error = rename_into_place(temporary, final_path); !error.empty()) {
    throw RenderError("render: " + error);
  }
}

}  // namespace ptnsb::render
