// tools::read_image: every image file an environment may name (OpenImageIO: PNM, PFM, Radiance HDR,
// EXR, PNG, DDS, ...), chiefly brdfkit's own checks of the header before the pixels are allocated
// and of the pixels after. OpenImageIO chooses the format by extension, so the input is written
// with the extension its first bytes suggest (.ppm when they suggest none). OpenImageIO itself is
// not instrumented: coverage is brdfkit's, a crash anywhere is still reported.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "brdfkit/core/error.hpp"
#include "brdfkit/tools/image_io.hpp"
#include "fuzz_support.hpp"

namespace {

const char* extension(const std::uint8_t* data, std::size_t size) {
  auto starts = [&](const char* magic, std::size_t n) {
    return size >= n && std::memcmp(data, magic, n) == 0;
  };
  if (starts("Pf", 2) || starts("PF", 2)) return ".pfm";
  if (starts("#?", 2)) return ".hdr";
  if (starts("\x76\x2f\x31\x01", 4)) return ".exr";
  if (starts("\x89PNG", 4)) return ".png";
  if (starts("II*", 4) || starts("MM\0*", 4)) return ".tif";
  if (starts("\xff\xd8", 2)) return ".jpg";
  if (starts("BM", 2)) return ".bmp";
  if (starts("DDS ", 4)) return ".dds";
  return ".ppm";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace brdfkit;
  const auto file = fuzz::write_input(std::string("input") + extension(data, size), data, size);
  try {
    const render::Image img = tools::read_image(file);
    fuzz::require(img.channels == 3 && img.width >= 1 && img.height >= 1 &&
                      img.width <= tools::kMaxImageSide && img.height <= tools::kMaxImageSide &&
                      img.data.size() == static_cast<std::size_t>(img.width) * img.height * 3,
                  "an image is RGB and within the size read_image accepts");
    const auto pixels = static_cast<long long>(img.width) * img.height;
    fuzz::require(pixels <= tools::kImageValuesAlwaysRead ||
                      pixels <= tools::kMaxValuesPerFileByte * static_cast<long long>(size),
                  "an image larger than 2^24 values holds at most 65536 per byte of its file");
    for (float v : img.data) fuzz::require(std::isfinite(v) && v >= 0, "radiance is finite, >= 0");
  } catch (const core::InputError&) {
  }
  return 0;
}
