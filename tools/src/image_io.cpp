#include "brdfkit/tools/image_io.hpp"

#include <dlfcn.h>
#include <png.h>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "brdfkit/core/error.hpp"
#include "brdfkit/core/io.hpp"
#include "image_reader_module.hpp"

namespace brdfkit::tools {
namespace {

// The OpenImageIO reader, loaded at the first image read (image_reader_module.cpp says why):
// $BRDFKIT_IMAGE_READER, else the installed module beside the executable's bin/, else the one
// in the build tree.
detail::ReadImageFn image_reader() {
  static const detail::ReadImageFn fn = [] {
    std::vector<std::string> tried;
    if (const char* e = std::getenv("BRDFKIT_IMAGE_READER"); e && *e) tried.emplace_back(e);
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) tried.push_back((exe.parent_path() / BRDFKIT_IMAGE_READER_FROM_BIN).string());
    tried.emplace_back(BRDFKIT_IMAGE_READER_BUILD);
    std::string errors;
    for (const std::string& path : tried) {
      if (!std::filesystem::exists(path, ec)) continue;
      if (void* h = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL))
        if (void* f = ::dlsym(h, detail::kReadImageSymbol))
          return reinterpret_cast<detail::ReadImageFn>(f);
      errors += std::string("; ") + ::dlerror();
    }
    throw std::runtime_error(
        "cannot load brdfkit's image reader (tried " + tried.front() +
        (tried.size() > 1 ? " and " + std::to_string(tried.size() - 1) + " more" : "") + ")" +
        errors);
  }();
  return fn;
}

// OpenEXR 3.1 (Debian 12) allocates the size an attribute claims before reading it: a 703-byte EXR
// whose "Software" string claimed 1.7 GB took that much memory and 15 s before it failed. So
// before OpenImageIO opens an EXR (which it recognises by content, whatever the extension), every
// attribute of its headers must fit in the file. And OpenEXR allocates a tile's buffers (several
// per file) when it opens a tiled file: a 649-byte EXR that claimed one 16384 x 16384 tile took
// 22 s under AddressSanitizer before OpenImageIO's open returned, so a tile is held to the same
// values-per-byte bound as the image (kMaxValuesPerFileByte) before OpenEXR sees it. What this
// walk does not understand it leaves to OpenEXR to report.
void check_exr_header(const std::filesystem::path& file) {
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
    long long channels = 0, tile_w = 0, tile_h = 0;
    std::uintmax_t tile_at = 0;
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
      if (type != "tiledesc" && type != "chlist") {
        in.seekg(n, std::ios::cur);
        continue;
      }
      std::string value(static_cast<std::size_t>(n), '\0');  // fits in the file: checked above
      if (!in.read(value.data(), n)) return;
      if (type == "tiledesc" && n >= 8) {  // uint32 x size, uint32 y size, a mode byte
        std::uint32_t xy[2];
        std::memcpy(xy, value.data(), sizeof xy);
        tile_w = xy[0];
        tile_h = xy[1];
        tile_at = at;
      } else if (type == "chlist") {  // per channel: a name, its NUL, 16 bytes; then a NUL
        channels = 0;
        for (std::size_t i = 0; i < value.size() && value[i] != '\0'; ++channels) {
          const std::size_t end = value.find('\0', i);
          if (end == std::string::npos) break;
          i = end + 17;
        }
      }
    }
    // in double: two uint32 sizes overflow a 64-bit product
    const double values = static_cast<double>(tile_w) * static_cast<double>(tile_h) *
                          static_cast<double>(std::max(1LL, channels));
    if (values > static_cast<double>(kImageValuesAlwaysRead) &&
        values > static_cast<double>(kMaxValuesPerFileByte) * static_cast<double>(size)) {
      char v[32];
      std::snprintf(v, sizeof v, "%.0f", values);
      throw core::InputError(file.string(), "byte " + std::to_string(tile_at),
                             "an EXR tile of " + std::to_string(tile_w) + " x " +
                                 std::to_string(tile_h) + " with " + std::to_string(channels) +
                                 " channels (" + v + " values) in a file of " +
                                 std::to_string(size) + " bytes; a complete file holds at most " +
                                 std::to_string(kMaxValuesPerFileByte) + " values per byte");
    }
    if (!multipart || attributes == 0) return;  // multipart: an empty header ends the headers
  }
}

}  // namespace

void write_exr(const std::filesystem::path& file, int width, int height,
               const std::vector<std::string>& channels, const std::vector<float>& pixels) {
  const std::size_t nc = channels.size();
  if (width <= 0 || height <= 0 || nc == 0 ||
      pixels.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * nc)
    throw std::invalid_argument("write_exr: " + std::to_string(pixels.size()) + " floats for " +
                                std::to_string(width) + " x " + std::to_string(height) + " x " +
                                std::to_string(nc));
  core::write_atomically(file, [&](const std::filesystem::path& tmp) {
    try {
      Imf::Header header(width, height);  // ZIP compression, as OpenImageIO wrote them
      header.insert("Software", Imf::StringAttribute("brdfkit"));
      Imf::FrameBuffer fb;
      const std::size_t xs = sizeof(float) * nc, ys = xs * static_cast<std::size_t>(width);
      for (std::size_t c = 0; c < nc; ++c) {
        header.channels().insert(channels[c], Imf::Channel(Imf::FLOAT));
        // const_cast: OpenEXR's Slice takes char*, and an OutputFile only reads it
        fb.insert(channels[c],
                  Imf::Slice(Imf::FLOAT,
                             const_cast<char*>(reinterpret_cast<const char*>(pixels.data() + c)),
                             xs, ys));
      }
      Imf::OutputFile out(tmp.c_str(), header);
      out.setFrameBuffer(fb);
      out.writePixels(height);
    } catch (const std::exception& e) {
      throw std::runtime_error("cannot write " + file.string() + ": " + e.what());
    }
  });
}

void write_png(const std::filesystem::path& file, int width, int height,
               const std::vector<unsigned char>& rgb) {
  if (width <= 0 || height <= 0 ||
      rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3)
    throw std::invalid_argument("write_png: " + std::to_string(rgb.size()) + " bytes for " +
                                std::to_string(width) + " x " + std::to_string(height) + " x 3");
  core::write_atomically(file, [&](const std::filesystem::path& tmp) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    image.width = static_cast<png_uint_32>(width);
    image.height = static_cast<png_uint_32>(height);
    image.format = PNG_FORMAT_RGB;
    if (!png_image_write_to_file(&image, tmp.c_str(), 0, rgb.data(), 0, nullptr))
      throw std::runtime_error("cannot write " + file.string() + ": " + image.message);
  });
}

unsigned char to_srgb8(float v) {
  v = std::clamp(v, 0.0f, 1.0f);
  const float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1 / 2.4f) - 0.055f;
  return static_cast<unsigned char>(std::lround(s * 255));
}

render::Image read_image(const std::filesystem::path& file) {
  check_exr_header(file);
  if (!std::filesystem::exists(file))
    throw core::InputError(file.string(), "", "cannot open the file");
  detail::ImageReadResult r;
  image_reader()(file.string().c_str(), &r);
  if (!r.ok) throw core::InputError(file.string(), r.field, r.message);
  render::Image img;
  img.width = r.width;
  img.height = r.height;
  img.channels = 3;
  img.data = std::move(r.rgb);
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
