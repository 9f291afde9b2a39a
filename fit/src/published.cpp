#include "brdfkit/fit/published.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string_view>

#include "brdfkit/core/error.hpp"
#include "brdfkit/core/io.hpp"

namespace brdfkit::fit {
namespace {

// name = Aggregate(Lambertian(albedo = [r, g, b]), MODEL(albedo = [r, g, b], K1 = a, K2 = b))
struct Row {
  std::string name;
  Rgb<double> kd, ks;
  double a, b;  // the values of the two named fields, in the file's order
  int line;
};

struct Shape {
  const char* model;  // "NganCookTorrance", "LowCookTorrance"
  const char* k1;
  const char* k2;
  // the published model's terms, by their material-JSON spellings (checked as the constants
  // below are compiled: a spelling with no entry does not compile)
  Distribution distribution;
  Masking masking;
  FresnelType fresnel;
  std::string text() const {
    return std::string("expected \"name = Aggregate(Lambertian(albedo = [r, g, b]), ") + model +
           "(albedo = [r, g, b], " + k1 + " = x, " + k2 + " = y))\"";
  }
};
// The published tables are a few hundred KB (Ngan's 100 materials); 16 MB is generous.
constexpr std::size_t kMaxFitFileBytes = std::size_t{16} << 20;
// Both papers' Cook-Torrance: Beckmann D and the V-cavity G; Ngan et al. 2005 with Schlick's
// Fresnel at wi.h (its "eta" field is f0), Loew et al. 2012 with the exact dielectric one.
constexpr Shape kNgan{"NganCookTorrance",
                      "eta",
                      "roughness",
                      term_from_json<Distribution>("beckmann").value(),
                      term_from_json<Masking>("v_cavity").value(),
                      term_from_json<FresnelType>("schlick").value()};
constexpr Shape kLow{"LowCookTorrance",
                     "roughness",
                     "eta",
                     term_from_json<Distribution>("beckmann").value(),
                     term_from_json<Masking>("v_cavity").value(),
                     term_from_json<FresnelType>("dielectric").value()};

// One line of the file, read token by token (a std::regex here recursed once per character and
// overflowed the stack on a long line, GCC bug 86164).
class NganLine {
 public:
  NganLine(std::string_view text, const std::filesystem::path& file, int line, const Shape& shape)
      : s_(text), file_(file), line_(line), shape_(shape.text()) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw core::InputError(file_.string(),
                           "line " + std::to_string(line_) + ", column " + std::to_string(pos_ + 1),
                           what);
  }
  void skip_space() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  void expect(std::string_view token) {
    skip_space();
    if (s_.substr(pos_, token.size()) != token) fail(shape_);
    pos_ += token.size();
  }
  std::string name() {
    skip_space();
    const std::size_t from = pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) ||
                                s_[pos_] == '_' || s_[pos_] == '.' || s_[pos_] == '-'))
      ++pos_;
    if (pos_ == from) fail(shape_);
    return std::string(s_.substr(from, pos_ - from));
  }
  double number() {
    skip_space();
    const std::size_t from = pos_;
    while (pos_ < s_.size() &&
           (std::isdigit(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '-' ||
            s_[pos_] == '+' || s_[pos_] == '.' || s_[pos_] == 'e' || s_[pos_] == 'E'))
      ++pos_;
    const std::string token(s_.substr(from, pos_ - from));
    char* end = nullptr;
    errno = 0;
    const double v = token.empty() ? 0 : std::strtod(token.c_str(), &end);
    if (token.empty() || end != token.c_str() + token.size() || !std::isfinite(v) ||
        errno == ERANGE) {
      pos_ = from;
      fail("expected a finite number, found \"" +
           excerpt(token.empty() ? s_.substr(from, 1) : std::string_view(token)) + "\"");
    }
    return v;
  }
  Rgb<double> rgb() {
    expect("[");
    Rgb<double> c;
    c.x = number();
    expect(",");
    c.y = number();
    expect(",");
    c.z = number();
    expect("]");
    return c;
  }
  void expect_end() {
    skip_space();
    if (pos_ != s_.size()) fail(shape_);
  }

 private:
  static std::string excerpt(std::string_view t) {
    return t.size() <= 24 ? std::string(t) : std::string(t.substr(0, 24)) + "...";
  }

  std::string_view s_;
  const std::filesystem::path& file_;
  int line_;
  std::string shape_;
  std::size_t pos_ = 0;
};

std::vector<Row> read_rows(const std::filesystem::path& file, const Shape& shape) {
  std::istringstream in(core::read_input_file(file, kMaxFitFileBytes, "published-fit file"));
  std::vector<Row> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    NganLine p(line, file, n, shape);
    Row r;
    r.line = n;
    r.name = p.name();
    p.expect("=");
    p.expect("Aggregate");
    p.expect("(");
    p.expect("Lambertian");
    p.expect("(");
    p.expect("albedo");
    p.expect("=");
    r.kd = p.rgb();
    p.expect(")");
    p.expect(",");
    p.expect(shape.model);
    p.expect("(");
    p.expect("albedo");
    p.expect("=");
    r.ks = p.rgb();
    p.expect(",");
    p.expect(shape.k1);
    p.expect("=");
    r.a = p.number();
    p.expect(",");
    p.expect(shape.k2);
    p.expect("=");
    r.b = p.number();
    p.expect(")");
    p.expect(")");
    p.expect_end();
    out.push_back(r);
  }
  if (out.empty())
    throw core::InputError(file.string(), "",
                           "no materials in the file (" + shape.text() + " on each line)");
  return out;
}

const Row& find_row(const std::vector<Row>& rows, const std::filesystem::path& file,
                    const std::string& name) {
  for (const Row& r : rows)
    if (r.name == name) return r;
  throw core::InputError(file.string(), "", "no material named \"" + name + "\"");
}

void validate_row(const MaterialParams<double>& p, const std::filesystem::path& file,
                  const Row& r) {
  try {
    validate(p);
  } catch (const std::invalid_argument& e) {
    throw core::InputError(file.string(), "line " + std::to_string(r.line), e.what());
  }
}

}  // namespace

std::vector<std::string> ngan_names(const std::filesystem::path& file) {
  std::vector<std::string> names;
  for (const auto& r : read_rows(file, kNgan)) names.push_back(r.name);
  return names;
}

Material import_ngan_cook_torrance(const std::filesystem::path& file, const std::string& name,
                                   bool as_published) {
  const std::vector<Row> rows = read_rows(file, kNgan);
  const Row& r = find_row(rows, file, name);
  Material m;
  m.name = name;
  m.description = "Ngan et al. 2005 Cook-Torrance fit of MERL " + name +
                  (as_published ? ", as published (pi denominator)"
                                : ", converted to brdfkit's convention (4 denominator, ks x 4/pi)");
  MaterialParams<double>& p = m.params;
  p.model = Model::cook_torrance;
  p.distribution = kNgan.distribution;
  p.masking = kNgan.masking;
  p.fresnel = kNgan.fresnel;
  p.schlick_cosine = SchlickCosine::h_dot_wi;
  p.f0 = Rgb<double>(r.a);
  p.alpha_x = p.alpha_y = r.b;
  p.kd = r.kd;
  // ks D G F / (pi c c) = (4 ks / pi) D G F / (4 c c)
  p.ks = as_published ? r.ks : r.ks * (4 / core::kPi);
  p.denominator = as_published ? Denominator::pi : Denominator::four;
  validate_row(p, file, r);
  return m;
}

std::vector<std::string> low_names(const std::filesystem::path& file) {
  std::vector<std::string> names;
  for (const auto& r : read_rows(file, kLow)) names.push_back(r.name);
  return names;
}

bool is_low_cook_torrance_file(const std::filesystem::path& file) {
  std::istringstream in(core::read_input_file(file, kMaxFitFileBytes, "published-fit file"));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line == "\r") continue;
    return line.find(std::string(kLow.model) + "(") != std::string::npos;
  }
  return false;
}

Material import_low_cook_torrance(const std::filesystem::path& file, const std::string& name) {
  const std::vector<Row> rows = read_rows(file, kLow);
  const Row& r = find_row(rows, file, name);
  Material m;
  m.name = name;
  m.description = "Loew et al. 2012 Cook-Torrance fit of MERL " + name +
                  ", converted to brdfkit's convention (4 denominator, ks x 4)";
  MaterialParams<double>& p = m.params;
  p.model = Model::cook_torrance;
  p.distribution = kLow.distribution;
  p.masking = kLow.masking;
  p.fresnel = kLow.fresnel;
  p.alpha_x = p.alpha_y = r.a;
  p.eta = Rgb<double>(r.b);
  p.kd = r.kd;
  // ks (pi D) G F / (pi c c) = (4 ks) D G F / (4 c c), D the normalised Beckmann
  p.ks = r.ks * 4.0;
  p.denominator = Denominator::four;
  validate_row(p, file, r);
  update_derived(p);
  return m;
}

}  // namespace brdfkit::fit
