#include "brdfkit/measured/color.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "brdfkit/core/error.hpp"

// the source tree's data/, a constant of the build's generated measured_paths.cpp
// (cmake/BrdfkitPaths.cmake)
extern "C" const char brdfkit_measured_source_data_dir[];

namespace brdfkit::measured {
namespace {

std::vector<std::vector<double>> read_csv_numbers(const std::filesystem::path& file,
                                                  std::size_t columns) {
  std::ifstream in(file);
  if (!in)
    throw core::InputError(file.string(), "",
                           "cannot open the file (set BRDFKIT_DATA_DIR to brdfkit's data/)");
  std::vector<std::vector<double>> rows;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line_no == 1 || line.empty()) continue;  // header
    std::vector<double> r;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      try {
        r.push_back(std::stod(cell));
      } catch (const std::exception&) {
        throw core::InputError(file.string(), "line " + std::to_string(line_no),
                               "expected numbers, found \"" + cell + "\"");
      }
    }
    if (r.size() != columns)
      throw core::InputError(
          file.string(), "line " + std::to_string(line_no),
          "expected " + std::to_string(columns) + " columns, found " + std::to_string(r.size()));
    rows.push_back(r);
  }
  return rows;
}

}  // namespace

Colorimetry Colorimetry::load(const std::filesystem::path& dir) {
  Colorimetry c;
  c.xbar_.assign(471, 0);
  c.ybar_.assign(471, 0);
  c.zbar_.assign(471, 0);
  c.d65_.assign(471, 0);
  for (const auto& r : read_csv_numbers(dir / "cie1931_2deg_xyz.csv", 4)) {
    const int i = static_cast<int>(std::lround(r[0])) - 360;
    if (i < 0 || i >= 471) continue;
    c.xbar_[i] = r[1];
    c.ybar_[i] = r[2];
    c.zbar_[i] = r[3];
  }
  for (const auto& r : read_csv_numbers(dir / "cie_d65.csv", 2)) {
    const int i = static_cast<int>(std::lround(r[0])) - 360;
    if (i >= 0 && i < 471) c.d65_[i] = r[1];
  }
  return c;
}

Vec3<double> Colorimetry::xyz(const std::vector<double>& wavelengths_nm,
                              const std::vector<double>& values) const {
  Vec3<double> sum(0);
  double norm = 0;
  for (std::size_t k = 0; k < wavelengths_nm.size(); ++k) {
    const int i = static_cast<int>(std::lround(wavelengths_nm[k])) - 360;
    if (i < 0 || i >= 471) continue;
    sum += Vec3<double>(xbar_[i], ybar_[i], zbar_[i]) * (d65_[i] * values[k]);
    norm += d65_[i] * ybar_[i];
  }
  return norm > 0 ? sum / norm : Vec3<double>(0);
}

Rgb<double> xyz_to_linear_srgb(const Vec3<double>& v) {
  return {3.2406 * v.x - 1.5372 * v.y - 0.4986 * v.z, -0.9689 * v.x + 1.8758 * v.y + 0.0415 * v.z,
          0.0557 * v.x - 0.2040 * v.y + 1.0570 * v.z};
}

std::filesystem::path data_dir() {
  if (const char* env = std::getenv("BRDFKIT_DATA_DIR")) return env;
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto share = exe.parent_path().parent_path() / "share" / "brdfkit";
    if (std::filesystem::exists(share / "cie" / "cie_d65.csv", ec)) return share;
  }
  return brdfkit_measured_source_data_dir;
}

}  // namespace brdfkit::measured
