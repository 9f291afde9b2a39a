// Image output for the CLI: linear EXR and 8-bit PNG through OpenImageIO, written atomically.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace brdfkit::cli {

/// Float image, interleaved channels (names like "R", "G", "B", "A").
void write_exr(const std::filesystem::path& file, int width, int height, const std::vector<std::string>& channels,
               const std::vector<float>& pixels);
/// 8-bit RGB image.
void write_png(const std::filesystem::path& file, int width, int height, const std::vector<unsigned char>& rgb);

/// Linear value to display 8-bit: Reinhard-free sRGB encoding of a value already in [0, 1].
unsigned char to_srgb8(float linear);

}  // namespace brdfkit::cli
