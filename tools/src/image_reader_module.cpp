// The OpenImageIO reader behind tools::read_image, built as a module that image_io.cpp loads
// (dlopen) the first time an image is read. OpenImageIO 2.4 on Debian 12 needs some 260 shared
// libraries (OpenCV, FFmpeg, GDAL, DCMTK, ...); linked into the CLI, loading them took 0.45 s of
// every brdfkit command, including the many that read no image.
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <iterator>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "brdfkit/tools/image_io.hpp"
#include "image_reader_module.hpp"

namespace {

// What core::InputError names; read_image() throws it.
struct Failure {
  std::string field, message;
};

using brdfkit::tools::claims_more_than_file_holds;
using brdfkit::tools::kMaxImageChannels;
using brdfkit::tools::kMaxImageSide;
using brdfkit::tools::kMaxValuesPerFileByte;

// What the header claims, refused before any pixel is read where no image brdfkit reads can
// be that: empty, too large for its side and channel limits or for the file's bytes, a volume,
// or a format an environment map never comes in.
void check_header(const std::string& file, const OIIO::ImageSpec& spec, const std::string& format) {
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) throw Failure{"", "empty image"};
  // from the header, before the pixels are allocated: a 64-byte header may claim 60000 x 60000
  if (spec.width > kMaxImageSide || spec.height > kMaxImageSide ||
      spec.nchannels > kMaxImageChannels)
    throw Failure{"header", "the image is " + std::to_string(spec.width) + " x " +
                                std::to_string(spec.height) + " with " +
                                std::to_string(spec.nchannels) + " channels; at most " +
                                std::to_string(kMaxImageSide) + " x " +
                                std::to_string(kMaxImageSide) + " with " +
                                std::to_string(kMaxImageChannels) + " channels is read"};
  // From the header too: how many values the file's bytes can hold. The decoders allocate before
  // they find the data missing (OpenImageIO 2.4 holds a whole interlaced PNG, OpenEXR 3.1 a whole
  // tile, and accepts a tile whose data is short), so a header alone must not be trusted with
  // gigabytes. The most values per byte of file, by format, on complete data:
  //   PNG: deflate inflates at most 1032:1 (zlib's technical notes), 1-bit samples 8 per byte and
  //     a 1-bit palette 3 channels per index: 24768.
  //   OpenEXR: ZIP 1032 bytes per byte (516 halves); RLE 64; PIZ's Huffman run codes ~450 bytes;
  //     PXR24 1032 x 4/3 bytes of float; B44A 16 halves in 3 bytes; DWAA/DWAB keep a half DC per
  //     8 x 8 block per channel, deflated: at most 64 x 1032 / 2 = 33024.
  //   JPEG: each block's DC needs a Huffman code of at least 1 bit; a chroma block subsampled
  //     4 x 4 covers 1024 pixels: 8192. Radiance HDR: RLE runs of 127 in 2 bytes per RGBE byte: 48
  //     (OpenImageIO 2.4 reads no old-style RLE, whose repeat pixels could go further: a file of
  //     them fails). PNM: 8.
  //   TIFF: the above for deflate, LZW (strings of at most 4096 bytes per 12-bit code, 1-bit
  //     samples: 21845); CCITT fax and ZSTD can exceed it on a blank page, which no environment is.
  // So 65536 values per byte refuses no complete file of these formats above 2^24 values.
  std::error_code ec;
  const std::uintmax_t file_bytes = std::filesystem::file_size(file, ec);
  const long long values = static_cast<long long>(spec.width) * spec.height * spec.nchannels;
  if (!ec &&
      claims_more_than_file_holds(static_cast<double>(values), static_cast<double>(file_bytes)))
    throw Failure{"header", "the image is " + std::to_string(spec.width) + " x " +
                                std::to_string(spec.height) + " with " +
                                std::to_string(spec.nchannels) + " channels (" +
                                std::to_string(values) + " values) in a file of " +
                                std::to_string(file_bytes) +
                                " bytes; a complete file holds at "
                                "most " +
                                std::to_string(kMaxValuesPerFileByte) + " values per byte"};
  // a volume (a DDS volume texture) has depth slices: read_image() wrote all of them, depth times
  // past the end of a buffer sized for one
  if (spec.depth != 1)
    throw Failure{"header", "a volume image of depth " + std::to_string(spec.depth) +
                                ", expected a 2-d image"};
  // Only the formats an environment map comes in. OpenImageIO 2.4's DDS reader overflowed its
  // buffer on a volume texture and loops for minutes on a 183-byte file the fuzzer made
  // (tests/data/fuzz/image/hang.dds); plugins an environment never needs are not trusted.
  static constexpr std::string_view kFormats[] = {"openexr", "hdr", "pnm", "png", "tiff", "jpeg"};
  if (std::find(std::begin(kFormats), std::end(kFormats), format) == std::end(kFormats))
    throw Failure{"header",
                  "a " + format +
                      " image; environment images are OpenEXR, Radiance HDR, PFM/PPM/PGM, "
                      "PNG, TIFF or JPEG"};
}

void read(const std::string& file, brdfkit::tools::detail::ImageReadResult& r) {
  auto in = OIIO::ImageInput::open(file);
  if (!in) {
    const std::string err = OIIO::geterror();
    throw Failure{"", err.empty() ? "cannot read the image" : err};
  }
  const OIIO::ImageSpec& spec = in->spec();
  check_header(file, spec, in->format_name());
  const int w = spec.width, h = spec.height, nc = spec.nchannels;
  const bool srgb = spec.format.basetype == OIIO::TypeDesc::UINT8 ||
                    spec.format.basetype == OIIO::TypeDesc::UINT16;
  r.width = w;
  r.height = h;
  std::vector<float>& out = r.rgb;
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
    if (!ok) throw Failure{"", "cannot read the pixels: " + in->geterror()};
    const std::size_t first = out.size();
    out.resize(first + 3 * n);
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) {
        float v =
            px[i * static_cast<std::size_t>(nc) + static_cast<std::size_t>(std::min(c, nc - 1))];
        if (srgb) v = v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
        if (!std::isfinite(v) || v < 0)
          throw Failure{
              "pixel (" + std::to_string(i % static_cast<std::size_t>(w)) + ", " +
                  std::to_string(static_cast<std::size_t>(y0) + i / static_cast<std::size_t>(w)) +
                  ")",
              "radiance must be finite and non-negative, found " + std::to_string(v)};
        out[first + i * 3 + static_cast<std::size_t>(c)] = v;
      }
  }
  in->close();
  r.ok = true;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) void brdfkit_tools_read_image_v1(
    const char* file, brdfkit::tools::detail::ImageReadResult* result) {
  try {
    read(file, *result);
  } catch (const Failure& f) {
    result->field = f.field;
    result->message = f.message;
  } catch (const std::exception& e) {
    result->message = std::string("cannot read the image: ") + e.what();
  } catch (...) {
    result->message = "cannot read the image";
  }
  if (!result->ok) result->rgb = {};
}
