#include "output.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

namespace brdfkit::cli {

Vec3<double> parse_direction(const std::string& text, const std::string& option) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      const double x = std::stod(item, &used);
      if (used != item.size()) throw std::invalid_argument("trailing characters");
      v.push_back(x);
    } catch (const std::exception&) {
      throw UsageError(option + ": expected three numbers x,y,z, found \"" + text + "\"");
    }
  }
  if (v.size() != 3)
    throw UsageError(option + ": expected three numbers x,y,z, found \"" + text + "\"");
  const Vec3<double> w(v[0], v[1], v[2]);
  const double len = std::sqrt(w.x * w.x + w.y * w.y + w.z * w.z);
  if (!std::isfinite(len) || len <= 0)
    throw UsageError(option + ": the direction must be finite and non-zero, found \"" + text +
                     "\"");
  return w / len;
}

std::string render_table(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width;
  for (const auto& r : rows)
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (width.size() <= i) width.push_back(0);
      width[i] = std::max(width[i], r[i].size());
    }
  std::string out;
  for (const auto& r : rows) {
    std::string line;
    for (std::size_t i = 0; i < r.size(); ++i) {
      line += r[i];
      if (i + 1 < r.size()) line += std::string(width[i] - r[i].size() + 2, ' ');
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  return out;
}

nlohmann::json rgb_json(const Rgb<double>& c) {
  return nlohmann::json::array({c.x, c.y, c.z});
}

std::string json_text(const nlohmann::json& j) {
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace brdfkit::cli
