// SHA-256 (FIPS 180-4, computed by libcrypto) of a file, to record which data a fit came from.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace brdfkit::fit {

std::string sha256_hex(std::string_view bytes);
/// Throws core::InputError if the file cannot be read.
std::string sha256_file(const std::filesystem::path& file);

}  // namespace brdfkit::fit
