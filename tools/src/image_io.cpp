#include "brdfkit/tools/image_io.hpp"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "brdfkit/core/error.hpp"
#include "brdfkit/core/io.hpp"

namespace brdfkit::tools {
namespace {

void write_image(const std::filesystem::path& file, const OIIO::ImageSpec& spec,
                 OIIO::TypeDesc type, const void* data) {
  core::write_atomically(file, [&](const std::filesystem::path& tmp) {
    auto out = OIIO::ImageOutput::create(tmp.string());
    if (!out) throw std::runtime_error("cannot write " + file.string() + ": " + OIIO::geterror());
    if (!out->open(tmp.string(), spec) || !out->write_image(type, data) || !out->close())
      throw std::runtime_error("cannot write " + file.string() + ": " + out->geterror());
  });
}

// OpenEXR 3.1 (Debian 12) allocates the size an attribute claims before reading it: a 703-byte EXR
// whose "Software" string claimed 1.7 GB took that much memory and 15 s before it failed. So
// before OpenImageIO opens an EXR (which it recognises by content, whatever the extension), every
// attribute of its headers must fit in the file. What this walk does not understand it leaves to
// OpenEXR to report.
void check_exr_attribute_sizes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  unsigned char head[8];
  if (!in.read(reinterpret_cast<char*>(head), sizeof head) ||
      std::memcmp(head, "\x76\x2f\x31\x01", 4) != 0)
    return;
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) return;
  const bool multipart = (head[5] & 0x10) != 0;  // version flag bit 12
  auto read_name = [&](std::string& s) {         // NUL-terminated, at most 255 characters
    s.clear();
    for (char c; in.get(c);) {
      if (c == '\0') return true;
      if (s.size() == 255) return false;
      s += c;
    }
    return false;
  };
  std::string name, type;
  for (;;) {  // each header is a list of attributes ended by an empty name
    int attributes = 0;
    for (;; ++attributes) {
      if (!read_name(name)) return;
      if (name.empty()) break;
      if (!read_name(type)) return;
      const auto at = static_cast<std::uintmax_t>(in.tellg());
      std::int32_t n = 0;
      if (!in.read(reinterpret_cast<char*>(&n), sizeof n)) return;
      if (n < 0 || at + sizeof n + static_cast<std::uintmax_t>(n) > size)
        throw core::InputError(
            file.string(), "byte " + std::to_string(at),
            "EXR attribute \"" + name.substr(0, 32) + "\" (" + type.substr(0, 32) + ") claims " +
                std::to_string(n) + " bytes, " +
                std::to_string(size - std::min(size, at + sizeof n)) + " follow in the file");
      in.seekg(n, std::ios::cur);
    }
    if (!multipart || attributes == 0) return;  // multipart: an empty header ends the headers
  }
}

}  // namespace

void write_exr(const std::filesystem::path& file, int width, int height,
               const std::vector<std::string>& channels, const std::vector<float>& pixels) {
  OIIO::ImageSpec spec(width, height, static_cast<int>(channels.size()), OIIO::TypeDesc::FLOAT);
  spec.channelnames = channels;
  spec.attribute("Software", "brdfkit");
  write_image(file, spec, OIIO::TypeDesc::FLOAT, pixels.data());
}

void write_png(const std::filesystem::path& file, int width, int height,
               const std::vector<unsigned char>& rgb) {
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  write_image(file, spec, OIIO::TypeDesc::UINT8, rgb.data());
}

unsigned char to_srgb8(float v) {
  v = std::clamp(v, 0.0f, 1.0f);
  const float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1 / 2.4f) - 0.055f;
  return static_cast<unsigned char>(std::lround(s * 255));
}

render::Image read_image(const std::filesystem::path& file) {
  check_exr_attribute_sizes(file);
  auto in = OIIO::ImageInput::open(file.string());
  if (!in) {
    std::string err = OIIO::geterror();
    if (!std::filesystem::exists(file)) err = "cannot open the file";
    throw core::InputError(file.string(), "", err.empty() ? "cannot read the image" : err);
  }
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
    throw core::InputError(file.string(), "", "empty image");
  // from the header, before the pixels are allocated: a 64-byte header may claim 60000 x 60000
  if (spec.width > kMaxImageSide || spec.height > kMaxImageSide ||
      spec.nchannels > kMaxImageChannels)
    throw core::InputError(
        file.string(), "header",
        "the image is " + std::to_string(spec.width) + " x " + std::to_string(spec.height) +
            " with " + std::to_string(spec.nchannels) + " channels; at most " +
            std::to_string(kMaxImageSide) + " x " + std::to_string(kMaxImageSide) + " with " +
            std::to_string(kMaxImageChannels) + " channels is read");
  // a volume (a DDS volume texture) has depth slices: read_image() wrote all of them, depth times
  // past the end of a buffer sized for one
  if (spec.depth != 1)
    throw core::InputError(
        file.string(), "header",
        "a volume image of depth " + std::to_string(spec.depth) + ", expected a 2-d image");
  // Only the formats an environment map comes in. OpenImageIO 2.4's DDS reader overflowed its
  // buffer on a volume texture and loops for minutes on a 183-byte file the fuzzer made
  // (tests/data/fuzz/image/hang.dds); plugins an environment never needs are not trusted.
  static constexpr std::string_view kFormats[] = {"openexr", "hdr", "pnm", "png", "tiff", "jpeg"};
  const std::string format = in->format_name();
  if (std::find(std::begin(kFormats), std::end(kFormats), format) == std::end(kFormats))
    throw core::InputError(file.string(), "header",
                           "a " + format +
                               " image; environment images are OpenEXR, Radiance HDR, PFM/PPM/PGM, "
                               "PNG, TIFF or JPEG");
  const int w = spec.width, h = spec.height, nc = spec.nchannels;
  const bool srgb = spec.format.basetype == OIIO::TypeDesc::UINT8 ||
                    spec.format.basetype == OIIO::TypeDesc::UINT16;
  render::Image img;
  img.width = w;
  img.height = h;
  img.channels = 3;
  // A band of rows at a time (about 64 MB of floats, whole rows of tiles), the image growing with
  // the rows read: a header that claims more pixels than the file holds fails at the first band
  // that is not there, instead of after allocating every pixel (a 22-byte PPM header that claims
  // 16384 x 16384 made the whole 3.2 GB).
  const int tile = std::max(1, spec.tile_height);
  const int band = std::max(tile, (1 << 24) / (w * nc) / tile * tile);
  std::vector<float> px;
  for (int y0 = 0; y0 < h; y0 += band) {
    const int y1 = std::min(h, y0 + band);
    const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(y1 - y0);
    px.resize(n * static_cast<std::size_t>(nc));
    const bool ok = spec.tile_width > 0
                        ? in->read_tiles(0, 0, spec.x, spec.x + w, spec.y + y0, spec.y + y1, spec.z,
                                         spec.z + 1, 0, nc, OIIO::TypeDesc::FLOAT, px.data())
                        : in->read_scanlines(0, 0, spec.y + y0, spec.y + y1, spec.z, 0, nc,
                                             OIIO::TypeDesc::FLOAT, px.data());
    if (!ok) throw core::InputError(file.string(), "", "cannot read the pixels: " + in->geterror());
    const std::size_t first = img.data.size();
    img.data.resize(first + 3 * n);
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) {
        float v =
            px[i * static_cast<std::size_t>(nc) + static_cast<std::size_t>(std::min(c, nc - 1))];
        if (srgb) v = v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
        if (!std::isfinite(v) || v < 0)
          throw core::InputError(
              file.string(),
              "pixel (" + std::to_string(i % static_cast<std::size_t>(w)) + ", " +
                  std::to_string(static_cast<std::size_t>(y0) + i / static_cast<std::size_t>(w)) +
                  ")",
              "radiance must be finite and non-negative, found " + std::to_string(v));
        img.data[first + i * 3 + static_cast<std::size_t>(c)] = v;
      }
  }
  in->close();
  return img;
}

void write_exr(const std::filesystem::path& file, const render::Image& rgb) {
  write_exr(file, rgb.width, rgb.height, {"R", "G", "B"}, rgb.data);
}

void write_tonemapped_png(const std::filesystem::path& file, const render::Image& rgb,
                          double exposure_ev) {
  const float k = static_cast<float>(std::exp2(exposure_ev));
  std::vector<unsigned char> out(static_cast<std::size_t>(rgb.width) * rgb.height * 3);
  for (std::size_t i = 0; i < out.size() / 3; ++i) {
    float c[3];
    float m = 0;
    for (int j = 0; j < 3; ++j) {
      c[j] = std::max(0.0f, rgb.data[i * 3 + static_cast<std::size_t>(j)] * k);
      m = std::max(m, c[j]);
    }
    // Reinhard on the largest channel keeps the hue; values below ~0.1 stay nearly linear
    const float scale = m > 0 ? (m / (1 + m)) / m : 0;
    for (int j = 0; j < 3; ++j) out[i * 3 + static_cast<std::size_t>(j)] = to_srgb8(c[j] * scale);
  }
  write_png(file, rgb.width, rgb.height, out);
}

}  // namespace brdfkit::tools
