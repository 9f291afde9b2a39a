// Image files through OpenImageIO: linear EXR and 8-bit PNG written atomically, and any image
// OpenImageIO reads (EXR, HDR, PNG, ...) read as linear float. Internal to the build (the CLI,
// tests, benchmarks and notebooks); the installed library takes images as brdfkit::render::Image.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "brdfkit/render/image.hpp"

namespace brdfkit::tools {

/// Float image, interleaved channels (names like "R", "G", "B", "A").
void write_exr(const std::filesystem::path& file, int width, int height,
               const std::vector<std::string>& channels, const std::vector<float>& pixels);
/// 8-bit RGB image.
void write_png(const std::filesystem::path& file, int width, int height,
               const std::vector<unsigned char>& rgb);

/// Linear value to display 8-bit: Reinhard-free sRGB encoding of a value already in [0, 1].
unsigned char to_srgb8(float linear);

/// Reads an image as float RGB (grey is copied to three channels, alpha dropped). 8-bit
/// formats are decoded from sRGB. Throws core::InputError naming the file.
/// The largest image read_image() accepts, checked from the header before the pixels are
/// allocated (a lat-long environment of 16384 x 8192 is 1.6 GB as float RGB).
inline constexpr int kMaxImageSide = 16384;
inline constexpr int kMaxImageChannels = 16;
/// An image of more than kImageValuesAlwaysRead values (width x height x channels) is read only
/// when its file holds at least one byte per kMaxValuesPerFileByte of them, also checked from the
/// header: a 74-byte interlaced PNG that claimed 16384 x 16384 x 4 took 2.3 GB before its pixels
/// were found missing. No compression an environment comes in reaches that ratio on real data
/// (image_reader_module.cpp derives each one's most); a file that claims more is not complete.
inline constexpr long long kImageValuesAlwaysRead = 1LL << 24;
inline constexpr long long kMaxValuesPerFileByte = 1LL << 16;
/// The rule above: whether an image of `values` values (width x height x channels) claims more
/// than a complete file of `file_bytes` bytes holds. In double: exact for counts below 2^53
/// (read_image's largest image is 16384 x 16384 x 16 = 2^32 values), and in range for an EXR
/// header's window, which may claim ~2^64 (far beyond any bound it is compared with).
inline bool claims_more_than_file_holds(double values, double file_bytes) {
  return values > static_cast<double>(kImageValuesAlwaysRead) &&
         values > static_cast<double>(kMaxValuesPerFileByte) * file_bytes;
}

render::Image read_image(const std::filesystem::path& file);
/// Linear RGB image -> EXR (R, G, B) and a tone-mapped 8-bit sRGB PNG (exposure 2^ev, then
/// x / (1 + x) on luminance-preserving channels clipped at 1).
void write_exr(const std::filesystem::path& file, const render::Image& rgb);
void write_tonemapped_png(const std::filesystem::path& file, const render::Image& rgb,
                          double exposure_ev = 0);

}  // namespace brdfkit::tools
