// Spectral n, k tables in the refractiveindex.info YAML layout ("type: tabulated nk", then
// rows "wavelength_um n k"), and their reduction to one value per RGB channel.
#pragma once

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "brdfkit/core/error.hpp"
#include "brdfkit/core/scalar.hpp"

namespace brdfkit {

struct NkSample {
  double wavelength_nm, n, k;
};

/// Reads the first "tabulated nk" block. Throws core::InputError naming the file and line.
inline std::vector<NkSample> read_nk_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw core::InputError(path, "", "cannot open the file");
  std::vector<NkSample> rows;
  std::string line;
  bool in_data = false, seen_type = false;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find("type: tabulated nk") != std::string::npos) {
      seen_type = true;
      continue;
    }
    if (seen_type && line.find("data: |") != std::string::npos) {
      in_data = true;
      continue;
    }
    if (!in_data) continue;
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos) break;
    if (line.find(':') != std::string::npos) break;  // next YAML key
    std::istringstream s(line);
    NkSample r{};
    if (!(s >> r.wavelength_nm >> r.n >> r.k))
      throw core::InputError(path, "line " + std::to_string(line_no),
                             "expected \"wavelength_um n k\"");
    r.wavelength_nm *= 1000;
    if (!(r.n > 0) || !(r.k >= 0))
      throw core::InputError(path, "line " + std::to_string(line_no), "n must be > 0 and k >= 0");
    rows.push_back(r);
  }
  if (rows.size() < 2) throw core::InputError(path, "", "no \"tabulated nk\" data block found");
  std::sort(rows.begin(), rows.end(),
            [](const NkSample& a, const NkSample& b) { return a.wavelength_nm < b.wavelength_nm; });
  return rows;
}

/// n and k at a wavelength by linear interpolation; throws std::out_of_range outside the table.
inline NkSample nk_at(const std::vector<NkSample>& t, double wavelength_nm) {
  if (t.empty() || wavelength_nm < t.front().wavelength_nm ||
      wavelength_nm > t.back().wavelength_nm)
    throw std::out_of_range("wavelength outside the n,k table");
  auto it = std::lower_bound(t.begin(), t.end(), wavelength_nm,
                             [](const NkSample& a, double w) { return a.wavelength_nm < w; });
  if (it == t.begin()) return *it;
  const NkSample& b = *it;
  const NkSample& a = *(it - 1);
  const double u = (wavelength_nm - a.wavelength_nm) / (b.wavelength_nm - a.wavelength_nm);
  return {wavelength_nm, a.n + u * (b.n - a.n), a.k + u * (b.k - a.k)};
}

}  // namespace brdfkit
