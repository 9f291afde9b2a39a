#include "brdfkit/tools/image_io.hpp"

#include <dlfcn.h>
#include <png.h>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>

#include <algorithm>
#include <cctype>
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

// the reader module in the build tree, a constant of the build's generated tools_paths.cpp
// (cmake/BrdfkitPaths.cmake)
extern "C" const char brdfkit_image_reader_build[];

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
    tried.emplace_back(brdfkit_image_reader_build);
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

// The size field of an attribute of each fixed-size type OpenEXR 3.1 knows. Its readers of these
// types read the type's bytes whatever the field says, so a field that disagrees puts OpenEXR's
// reading somewhere else in the file than a walk that trusts the field (and the rest of its header
// unchecked: fuzz_image found a 980 MB attribute that way). -1: not a fixed-size type.
int exr_fixed_size(std::string_view type) {
  // clang-format off
  static constexpr std::pair<std::string_view, int> kSizes[] = {
      {"box2i", 16}, {"box2f", 16}, {"chromaticities", 32}, {"compression", 1},
      {"deepImageState", 1}, {"double", 8}, {"envmap", 1}, {"float", 4}, {"int", 4},
      {"keycode", 28}, {"lineOrder", 1}, {"m33f", 36}, {"m33d", 72}, {"m44f", 64}, {"m44d", 128},
      {"rational", 8}, {"tiledesc", 9}, {"timecode", 8}, {"v2i", 8}, {"v2f", 8}, {"v2d", 16},
      {"v3i", 12}, {"v3f", 12}, {"v3d", 24}};
  // clang-format on
  for (const auto& [name, bytes] : kSizes)
    if (name == type) return bytes;
  return -1;
}

// What one EXR header (one part) says that its checks read, and where it says it.
struct ExrPart {
  long long channels = 0, tile_w = 0, tile_h = 0, chunk_count = -1;
  std::int32_t window[4] = {};
  int compression = -1;
  std::uintmax_t tile_at = 0, window_at = 0, chunk_count_at = 0;
};

// The walk over an EXR's headers (check_exr_header): reads them as OpenEXR does and refuses,
// naming the byte, what cannot describe a complete file of `size` bytes.
class ExrHeaderWalk {
 public:
  ExrHeaderWalk(std::ifstream& in, const std::filesystem::path& file, std::uintmax_t size)
      : in_(in), file_(file), size_(size) {}

  // at: the 0-based stream offset; the message counts bytes from 1, as every reader's does
  [[noreturn]] void refuse(std::uintmax_t at, const std::string& message) const {
    throw core::InputError(file_.string(), "byte " + std::to_string(at + 1), message);
  }

  // NUL-terminated, <= 255 characters
  void read_name(std::string& s, const char* what) {
    const auto at = static_cast<std::uintmax_t>(in_.tellg());
    s.clear();
    for (char c; in_.get(c);) {
      if (c == '\0') return;
      if (s.size() == 255)
        refuse(at, std::string("an EXR ") + what + " longer than 255 characters");
      s += c;
    }
    refuse(at, "the file ends inside an EXR header");
  }

  // One attribute after its name: its type and size, checked against the file and the type,
  // and the value of each type the part's checks read.
  void attribute(const std::string& name, ExrPart& part) {
    std::string type;
    read_name(type, "attribute type name");
    const auto at = static_cast<std::uintmax_t>(in_.tellg());
    std::int32_t n = 0;
    if (!in_.read(reinterpret_cast<char*>(&n), sizeof n))
      refuse(at, "the file ends inside an EXR header");
    const std::string what = "EXR attribute \"" + name.substr(0, 32) + "\" (" + type.substr(0, 32) +
                             ") claims " + std::to_string(n) + " bytes";
    if (n < 0 || at + sizeof n + static_cast<std::uintmax_t>(n) > size_)
      refuse(at, what + ", " + std::to_string(size_ - std::min(size_, at + sizeof n)) +
                     " follow in the file");
    if (const int fixed = exr_fixed_size(type); fixed >= 0 && n != fixed)
      refuse(at, what + "; its type has " + std::to_string(fixed));
    static constexpr std::string_view kRead[] = {"chlist", "tiledesc", "box2i",       "compression",
                                                 "int",    "preview",  "stringvector"};
    if (std::find(std::begin(kRead), std::end(kRead), type) == std::end(kRead)) {
      in_.seekg(n, std::ios::cur);
      return;
    }
    std::string value(static_cast<std::size_t>(n), '\0');  // fits in the file: checked above
    if (!in_.read(value.data(), n)) refuse(at, "the file ends inside an EXR header");
    read_value(name, type, value, at, what, part);
  }

  // The part's image, its tiles and its chunk table against the file's size.
  void check_part(const ExrPart& p) const {
    const double nc = static_cast<double>(std::max(1LL, p.channels));
    if (p.window_at != 0) check_window(p, nc);
    if (p.chunk_count > 0 && 8.0 * static_cast<double>(p.chunk_count) > static_cast<double>(size_))
      refuse(p.chunk_count_at, "an EXR part of " + std::to_string(p.chunk_count) +
                                   " chunks, whose offsets alone take " +
                                   count(8.0 * static_cast<double>(p.chunk_count)) +
                                   " bytes, in a file of " + std::to_string(size_) + " bytes");
    const double tile_values = static_cast<double>(p.tile_w) * static_cast<double>(p.tile_h) * nc;
    if (too_many_values(tile_values))
      refuse(p.tile_at, "an EXR tile of " + std::to_string(p.tile_w) + " x " +
                            std::to_string(p.tile_h) + " with " + std::to_string(p.channels) +
                            " channels (" + count(tile_values) + " values) in a file of " +
                            std::to_string(size_) + " bytes; a complete file holds at most " +
                            std::to_string(kMaxValuesPerFileByte) + " values per byte");
  }

 private:
  static std::uint32_t le32(const char* p) {
    std::uint32_t v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  static std::string count(double v) {
    char s[32];
    std::snprintf(s, sizeof s, "%.0f", v);
    return std::string(s);
  }
  bool too_many_values(double values) const {
    return claims_more_than_file_holds(values, static_cast<double>(size_));
  }

  void read_value(const std::string& name, const std::string& type, const std::string& value,
                  std::uintmax_t at, const std::string& what, ExrPart& part) const {
    const char* v = value.data();
    const auto n = static_cast<std::int32_t>(value.size());
    if (type == "chlist") {  // per channel: a name, its NUL, 16 bytes; then a NUL
      part.channels = 0;
      std::size_t i = 0;
      for (;; ++part.channels) {
        const std::size_t end = value.find('\0', i);
        if (end == std::string::npos || end - i > 255)
          refuse(at, what + "; a channel name in them is not NUL-terminated within 255 characters");
        if (end == i) {
          if (end + 1 != value.size())
            refuse(at, what + "; the channel list ends after " + std::to_string(end + 1));
          break;
        }
        i = end + 17;
        if (i > value.size()) refuse(at, what + "; a channel in them is cut off");
      }
    } else if (type == "tiledesc") {  // uint32 x size, uint32 y size, a mode byte
      part.tile_w = le32(v);
      part.tile_h = le32(v + 4);
      part.tile_at = at;
    } else if (type == "box2i" && name == "dataWindow") {
      std::memcpy(part.window, v, sizeof part.window);
      part.window_at = at;
    } else if (type == "compression") {
      part.compression = static_cast<unsigned char>(v[0]);
    } else if (type == "int" && name == "chunkCount") {
      part.chunk_count = static_cast<std::int32_t>(le32(v));
      part.chunk_count_at = at;
    } else if (type == "preview") {  // uint32 width, uint32 height, 4 bytes per pixel
      if (n < 8 || 8 + 4.0 * le32(v) * le32(v + 4) != n)
        refuse(at, what + "; a preview image of " +
                       (n < 8 ? std::string("?") : std::to_string(le32(v))) + " x " +
                       (n < 8 ? std::string("?") : std::to_string(le32(v + 4))) +
                       " takes 8 + 4 bytes per pixel");
    } else if (type == "stringvector") {  // int32 length, then the characters, repeated
      for (std::size_t i = 0; i < value.size();) {
        const std::int32_t len =
            i + 4 <= value.size() ? static_cast<std::int32_t>(le32(v + i)) : -1;
        if (len < 0 || i + 4 + static_cast<std::size_t>(len) > value.size())
          refuse(at,
                 what + "; a string from their byte " + std::to_string(i + 1) + " on does not fit");
        i += 4 + static_cast<std::size_t>(len);
      }
    }
  }

  // the image: its data window's values, and one 8-byte offset per chunk
  void check_window(const ExrPart& p, double nc) const {
    const double w = static_cast<double>(p.window[2]) - p.window[0] + 1,
                 h = static_cast<double>(p.window[3]) - p.window[1] + 1;
    if (!(w >= 1 && h >= 1)) return;
    if (too_many_values(w * h * nc))
      refuse(p.window_at, "an EXR data window of " + count(w) + " x " + count(h) + " with " +
                              std::to_string(p.channels) + " channels (" + count(w * h * nc) +
                              " values) in a file of " + std::to_string(size_) +
                              " bytes; a complete file holds at most " +
                              std::to_string(kMaxValuesPerFileByte) + " values per byte");
    // scan lines per chunk by compression: none, RLE, ZIPS 1; ZIP, PXR24 16; PIZ, B44(A),
    // DWAA 32; DWAB 256 (an unknown one: 256, the fewest chunks)
    static constexpr int kLines[] = {1, 1, 1, 16, 32, 16, 32, 32, 32, 256};
    const double chunks =
        p.tile_w > 0 && p.tile_h > 0
            ? std::ceil(w / static_cast<double>(p.tile_w)) *
                  std::ceil(h / static_cast<double>(p.tile_h))
            : std::ceil(h /
                        (p.compression >= 0 && p.compression < 10 ? kLines[p.compression] : 256));
    if (8 * chunks > static_cast<double>(size_))
      refuse(p.window_at, "an EXR data window of " + count(w) + " x " + count(h) + " in " +
                              count(chunks) + " chunks, whose offsets alone take " +
                              count(8 * chunks) + " bytes, in a file of " + std::to_string(size_) +
                              " bytes");
  }

  std::ifstream& in_;
  const std::filesystem::path& file_;
  std::uintmax_t size_;
};

// OpenEXR 3.1 (Debian 12) allocates what a header claims before it reads the data: a 703-byte EXR
// whose "Software" string claimed 1.7 GB took that much memory and 15 s before it failed; its open
// allocates a tile's buffers (a 649-byte EXR claiming one 16384 x 16384 tile took 22 s under
// AddressSanitizer) and a table of every chunk's offset. So before OpenImageIO opens an EXR
// (which it recognises by content, whatever the extension), its headers are walked as OpenEXR
// reads them, and refused where they cannot describe a complete file: an attribute larger than
// the file, a fixed-size type whose size field disagrees with it, a channel list, preview or
// string vector whose contents do not fill its size exactly, an image or a tile of more values
// than kMaxValuesPerFileByte per byte of the file, more chunks than the file has 8-byte offsets
// for. What the walk does not recognise (a file cut short in a header) it refuses too.
void check_exr_header(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  unsigned char head[8];
  if (!in.read(reinterpret_cast<char*>(head), sizeof head) ||
      std::memcmp(head, "\x76\x2f\x31\x01", 4) != 0)
    return;
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) return;
  ExrHeaderWalk walk(in, file, size);
  const bool multipart = (head[5] & 0x10) != 0;  // version flag bit 12
  std::string name;
  for (;;) {  // each header is a list of attributes ended by an empty name
    ExrPart part;
    int attributes = 0;
    for (;; ++attributes) {
      walk.read_name(name, "attribute name");
      if (name.empty()) break;
      walk.attribute(name, part);
    }
    walk.check_part(part);
    if (!multipart || attributes == 0) return;  // multipart: an empty header ends the headers
  }
}

// A PNG's chunks, walked beside the EXR headers and for the same reason: libpng allocates the
// length a chunk states when it reads it (OpenImageIO keeps the unknown ones), so a 322-byte file
// whose tEXt chunk claimed 1.85 GB took 2.1 GB (fuzz_image found it). Before OpenImageIO opens a
// PNG, every chunk up to IEND must fit in what the file holds.
void check_png_chunks(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  unsigned char head[8];
  if (!in.read(reinterpret_cast<char*>(head), 8) ||
      std::string_view(reinterpret_cast<const char*>(head), 8) != "\x89PNG\r\n\x1a\n")
    return;  // not a PNG: OpenImageIO says so, or reads it as what it is
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) return;
  std::uint64_t pos = 8;
  while (pos + 8 <= size) {
    in.seekg(static_cast<std::streamoff>(pos));
    if (!in.read(reinterpret_cast<char*>(head), 8)) return;
    const std::uint64_t length = (std::uint64_t{head[0]} << 24) | (std::uint64_t{head[1]} << 16) |
                                 (std::uint64_t{head[2]} << 8) | head[3];
    std::string type;
    for (int k = 4; k < 8; ++k) type += std::isprint(head[k]) ? static_cast<char>(head[k]) : '?';
    if (length > size - pos - 8 || size - pos - 8 - length < 4)
      // pos is the chunk's 0-based offset; the message counts bytes from 1, as every reader's
      throw core::InputError(file.string(), "byte " + std::to_string(pos + 1),
                             "PNG chunk \"" + type + "\" claims " + std::to_string(length) +
                                 " bytes of data; the file holds " +
                                 std::to_string(size - pos - 8 < 4 ? 0 : size - pos - 12) +
                                 " after its header");
    if (type == "IEND") return;
    pos += 12 + length;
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
  core::note_input(file);
  check_exr_header(file);
  check_png_chunks(file);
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
