#include "brdfkit/fit/published.hpp"

#include <fstream>
#include <regex>

#include "brdfkit/error.hpp"

namespace brdfkit::fit {
namespace {

struct NganRow {
  std::string name;
  Rgb<double> kd, ks;
  double f0, m;
  int line;
};

std::vector<NganRow> read_ngan(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "", "cannot open the file");
  const std::string num = R"(\s*([-+0-9.eE]+)\s*)";
  const std::regex row(R"(^\s*([A-Za-z0-9_.-]+)\s*=\s*Aggregate\(\s*Lambertian\(\s*albedo\s*=\s*\[)" + num + "," + num + "," +
                       num + R"(\]\s*\)\s*,\s*NganCookTorrance\(\s*albedo\s*=\s*\[)" + num + "," + num + "," + num +
                       R"(\]\s*,\s*eta\s*=)" + num + R"(,\s*roughness\s*=)" + num + R"(\)\s*\)\s*$)");
  std::vector<NganRow> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::smatch m;
    if (!std::regex_match(line, m, row))
      throw InputError(file.string(), "line " + std::to_string(n),
                       "expected \"name = Aggregate(Lambertian(albedo = [r, g, b]), NganCookTorrance(albedo = [r, g, b], eta = f0, roughness = m))\"");
    auto d = [&](int i) { return std::stod(m[static_cast<std::size_t>(i)].str()); };
    out.push_back({m[1].str(), {d(2), d(3), d(4)}, {d(5), d(6), d(7)}, d(8), d(9), n});
  }
  return out;
}

}  // namespace

std::vector<std::string> ngan_names(const std::filesystem::path& file) {
  std::vector<std::string> names;
  for (const auto& r : read_ngan(file)) names.push_back(r.name);
  return names;
}

Material import_ngan_cook_torrance(const std::filesystem::path& file, const std::string& name, bool as_published) {
  for (const auto& r : read_ngan(file)) {
    if (r.name != name) continue;
    Material m;
    m.name = name;
    m.description = "Ngan et al. 2005 Cook-Torrance fit of MERL " + name + (as_published ? ", as published (pi denominator)" : ", converted to brdfkit's convention (4 denominator, ks x 4/pi)");
    MaterialParams<double>& p = m.params;
    p.model = Model::cook_torrance;
    p.distribution = Distribution::beckmann;
    p.masking = Masking::v_cavity;
    p.fresnel = FresnelType::schlick;
    p.schlick_cosine = SchlickCosine::h_dot_wi;
    p.f0 = Rgb<double>(r.f0);
    p.alpha_x = p.alpha_y = r.m;
    p.kd = r.kd;
    // ks D G F / (pi c c) = (4 ks / pi) D G F / (4 c c)
    p.ks = as_published ? r.ks : r.ks * (4 / math::kPi);
    p.denominator = as_published ? Denominator::pi : Denominator::four;
    try {
      validate(p);
    } catch (const std::invalid_argument& e) {
      throw InputError(file.string(), "line " + std::to_string(r.line), e.what());
    }
    return m;
  }
  throw InputError(file.string(), "", "no material named \"" + name + "\"");
}

}  // namespace brdfkit::fit
