#include "image_io.hpp"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "brdfkit/io.hpp"

namespace brdfkit::cli {
namespace {

void write_image(const std::filesystem::path& file, const OIIO::ImageSpec& spec, OIIO::TypeDesc type, const void* data) {
  write_atomically(file, [&](const std::filesystem::path& tmp) {
    auto out = OIIO::ImageOutput::create(tmp.string());
    if (!out) throw std::runtime_error("cannot write " + file.string() + ": " + OIIO::geterror());
    if (!out->open(tmp.string(), spec) || !out->write_image(type, data) || !out->close())
      throw std::runtime_error("cannot write " + file.string() + ": " + out->geterror());
  });
}

}  // namespace

void write_exr(const std::filesystem::path& file, int width, int height, const std::vector<std::string>& channels,
               const std::vector<float>& pixels) {
  OIIO::ImageSpec spec(width, height, static_cast<int>(channels.size()), OIIO::TypeDesc::FLOAT);
  spec.channelnames = channels;
  spec.attribute("Software", "brdfkit");
  write_image(file, spec, OIIO::TypeDesc::FLOAT, pixels.data());
}

void write_png(const std::filesystem::path& file, int width, int height, const std::vector<unsigned char>& rgb) {
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  write_image(file, spec, OIIO::TypeDesc::UINT8, rgb.data());
}

unsigned char to_srgb8(float v) {
  v = std::clamp(v, 0.0f, 1.0f);
  const float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1 / 2.4f) - 0.055f;
  return static_cast<unsigned char>(std::lround(s * 255));
}

}  // namespace brdfkit::cli
