// PNG files of rendered frames with libpng's simplified API (png_image, libpng >= 1.6), which
// reports errors through the png_image instead of longjmp.
#include <png.h>

#include <cstdlib>
#include <cstring>
#include <memory>

#include "engine/core/errors.hpp"
#include "engine/io/atomic_file.hpp"
#include "engine/render/offscreen/offscreen.hpp"

namespace camber::render {

std::vector<std::uint8_t> encodePng(const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != 4 * static_cast<size_t>(image.width) * static_cast<size_t>(image.height))
    throw InputError("", "", "cannot encode a PNG of " + std::to_string(image.width) + " x " + std::to_string(image.height) +
                                 " pixels from " + std::to_string(image.rgba.size()) + " bytes");
  // Opaque: RGB rows
  std::vector<std::uint8_t> rgb(3 * static_cast<size_t>(image.width) * static_cast<size_t>(image.height));
  for (size_t i = 0, n = rgb.size() / 3; i < n; ++i) std::memcpy(&rgb[3 * i], &image.rgba[4 * i], 3);
  png_image pi;
  std::memset(&pi, 0, sizeof pi);
  pi.version = PNG_IMAGE_VERSION;
  pi.width = static_cast<png_uint_32>(image.width);
  pi.height = static_cast<png_uint_32>(image.height);
  pi.format = PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&pi, nullptr, &size, 0, rgb.data(), 0, nullptr) || size == 0)
    throw InputError("", "", std::string("cannot encode the PNG: ") + pi.message);
  std::vector<std::uint8_t> out(size);
  if (!png_image_write_to_memory(&pi, out.data(), &size, 0, rgb.data(), 0, nullptr))
    throw InputError("", "", std::string("cannot encode the PNG: ") + pi.message);
  out.resize(size);
  return out;
}

void writePng(const std::string& path, const Image& image) {
  std::vector<std::uint8_t> data;
  try {
    data = encodePng(image);
  } catch (const InputError& e) {
    throw InputError(path, "", e.what());
  }
  writeFileAtomically(path, [&](std::ostream& o) {
    o.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size()));
  });
}

Image readPng(const std::string& path) {
  png_image pi;
  std::memset(&pi, 0, sizeof pi);
  pi.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&pi, path.c_str()))
    throw InputError(path, "", std::string("cannot read the PNG: ") + pi.message);
  pi.format = PNG_FORMAT_RGBA;
  Image img;
  img.width = static_cast<int>(pi.width);
  img.height = static_cast<int>(pi.height);
  img.rgba.resize(PNG_IMAGE_SIZE(pi));
  if (!png_image_finish_read(&pi, nullptr, img.rgba.data(), 0, nullptr)) {
    const std::string msg = pi.message;
    png_image_free(&pi);
    throw InputError(path, "", "cannot decode the PNG: " + msg);
  }
  return img;
}

}  // namespace camber::render
