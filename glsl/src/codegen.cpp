#include "brdfkit/glsl/codegen.hpp"

#include "embedded_glsl.hpp"

#include "brdfkit/core/format.hpp"
#include "brdfkit/core/gauss_legendre.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace brdfkit::glsl {
namespace {

// ---------------------------------------------------------------------------------------------
// The term functions, each the GLSL twin of the C++ function named in its first comment line:
// GLSL files beside the C++ headers (file_snippets(); the Smith functions are templates, one per
// Lambda, find_snippet()), and the Gaussian's run-time normalisation, generated here.
struct Snippet {
  std::vector<std::string> needs;
  std::string code;
};

// brdfkit::gaussian_d_norm in GLSL, for the one export whose alpha can change at run time (the
// BRDF Explorer's slider), where k cannot be a literal. The same four 16-point Gauss-Legendre
// panels as the C++ (nodes and weights printed from brdfkit::core::GaussLegendre<16>), with
// sin(m s) cos(m s) = sin(2 m s) / 2 by an odd series: 2 m s lies in [0, pi], folded to
// [0, pi/2], where the series to x^15 is exact to float rounding (GLSL sets no precision for sin).
Snippet gaussian_norm_snippet() {
  const auto& rule = core::GaussLegendre<16>::get();
  std::ostringstream o;
  o << "// brdfkit::gaussian_d_norm (brdf/gaussian.hpp): k = 1 / (2 pi m integral_0^s_max "
       "exp(-s^2) sin(m s) cos(m s) ds),\n"
       "// s_max = min(pi / (2 m), 10), four 16-point Gauss-Legendre panels\n"
       "float bk_half_sin_2x(float x) {\n"
       "  float y = x > 0.785398163 ? 1.57079633 - x : x;\n"
       "  float y2 = 4.0 * y * y;\n"
       "  float s = 2.0 * y * (1.0 + y2 * (-0.166666667 + y2 * (0.00833333333 + y2 * "
       "(-0.000198412698 + y2 * (2.75573192e-06 + y2 * "
       "(-2.50521084e-08 + y2 * (1.60590438e-10 + y2 * -7.64716373e-13)))))));\n"
       "  return 0.5 * s;\n"
       "}\n"
       "float bk_gaussian_d_norm(float m) {\n"
       "  const float x[8] = float[8](";
  for (int i = 0; i < 8; ++i)
    o << (i ? ", " : "") << literal(rule.x[static_cast<std::size_t>(15 - i)]);
  o << ");\n  const float w[8] = float[8](";
  for (int i = 0; i < 8; ++i)
    o << (i ? ", " : "") << literal(rule.w[static_cast<std::size_t>(15 - i)]);
  o << ");\n"
       "  float s_max = min(1.57079633 / m, 10.0);\n"
       "  float integral = 0.0;\n"
       "  for (int p = 0; p < 4; ++p) {\n"
       "    float half_ = 0.125 * s_max;\n"
       "    float mid = s_max * (0.25 * float(p) + 0.125);\n"
       "    float panel = 0.0;\n"
       "    for (int i = 0; i < 8; ++i) {\n"
       "      float lo = mid - half_ * x[i];\n"
       "      float hi = mid + half_ * x[i];\n"
       "      panel += w[i] * (exp(-lo * lo) * bk_half_sin_2x(m * lo) + exp(-hi * hi) * "
       "bk_half_sin_2x(m * hi));\n"
       "    }\n"
       "    integral += panel * half_;\n"
       "  }\n"
       "  return 1.0 / (6.28318531 * m * integral);\n"
       "}\n";
  return {{}, o.str()};
}

// The term functions kept as GLSL files beside their C++ headers (ggx.glsl beside ggx.hpp,
// embedded by glsl/CMakeLists.txt). A file holds one or more functions, each starting at a
// comment line "// brdfkit::<its C++ twin>" and named by the first bk_ identifier its code calls
// with "(" (its definition); a line "// needs: f g" names the functions it calls, and is not
// emitted. A file whose code comes before its first such line, or two functions of one name,
// are an error of the build's GLSL files, reported at the first export.
const std::map<std::string, Snippet>& file_snippets() {
  static const std::map<std::string, Snippet> s = [] {
    std::map<std::string, Snippet> m;
    const std::regex definition(R"((bk_\w+)\s*\()");
    for (std::size_t i = 0; i < detail::kEmbeddedGlslCount; ++i) {
      const detail::EmbeddedGlsl& f = detail::kEmbeddedGlsl[i];
      const std::string where = std::string(f.name) + ".glsl";
      std::vector<Snippet> blocks;
      std::istringstream in{std::string(f.code)};
      for (std::string line; std::getline(in, line);) {
        if (line.rfind("// brdfkit::", 0) == 0) blocks.emplace_back();
        if (blocks.empty()) {
          if (line.empty()) continue;
          throw std::logic_error(where + ": code before the first \"// brdfkit::\" line");
        }
        if (line.rfind("// needs:", 0) == 0) {
          std::istringstream names(line.substr(9));
          for (std::string n; names >> n;) blocks.back().needs.push_back(n);
        } else {
          blocks.back().code += line + "\n";
        }
      }
      for (Snippet& b : blocks) {
        while (b.code.size() >= 2 && b.code.ends_with("\n\n")) b.code.pop_back();
        std::string n;
        std::istringstream lines(b.code);
        for (std::string line; n.empty() && std::getline(lines, line);)
          if (std::smatch d; line.rfind("//", 0) != 0 && std::regex_search(line, d, definition))
            n = d[1].str();
        if (n.empty()) throw std::logic_error(where + ": a function without a bk_ definition");
        if (!m.emplace(n, std::move(b)).second)
          throw std::logic_error(where + ": " + n + " is defined twice");
      }
    }
    return m;
  }();
  return s;
}

// A function whose name ends in _FORM (bk_smith_g1_FORM, smith.glsl) stands for one function per
// Smith Lambda: bk_smith_g1_exact, bk_smith_g1_rational, bk_smith_g1_ggx, ..., with FORM
// replaced by what follows the rest of its name, everywhere in its code and its needs. A name
// that no function has, nor any template, is an error of codegen (never of the input).
Snippet find_snippet(const std::string& name) {
  if (name == "bk_gaussian_d_norm") return gaussian_norm_snippet();
  const auto& files = file_snippets();
  if (auto it = files.find(name); it != files.end()) return it->second;
  constexpr std::string_view kForm = "FORM";
  for (const auto& [stem, snippet] : files) {
    if (!stem.ends_with(kForm)) continue;
    const std::string prefix = stem.substr(0, stem.size() - kForm.size());
    if (name.size() <= prefix.size() || name.rfind(prefix, 0) != 0) continue;
    const std::string form = name.substr(prefix.size());
    auto fill = [&](std::string text) {
      for (std::size_t at; (at = text.find(kForm)) != std::string::npos;)
        text.replace(at, kForm.size(), form);
      return text;
    };
    Snippet out{{}, fill(snippet.code)};
    for (const std::string& n : snippet.needs) out.needs.push_back(fill(n));
    return out;
  }
  throw std::logic_error("no GLSL snippet " + name);
}

// Emits snippets once each, dependencies first.
class Emitter {
 public:
  void need(const std::string& name) {
    if (done_.count(name)) return;
    done_.insert(name);
    const Snippet s = find_snippet(name);
    for (const auto& d : s.needs) need(d);
    out_ << s.code << "\n";
  }
  std::string str() const { return out_.str(); }

 private:
  std::set<std::string> done_;
  std::ostringstream out_;
};

// GLSL twins, by the names in the table of terms (brdf/model.hpp)
std::string form_name(SmithForm f) {
  return std::string(term(f).glsl);
}

std::string d_function(const MaterialParams<double>& p) {
  return std::string(term(p.distribution).glsl);
}
std::string g_function(const MaterialParams<double>& p) {
  const std::string name(term(p.masking).glsl);
  if (!term(p.masking).smith) return name;
  // a Lambda with one (exact) form, GGX's, is named after its distribution (bk_smith_lambda_ggx)
  const auto& d = term(p.distribution);
  return name + "_" + (d.rational_lambda ? form_name(p.smith_form) : std::string(d.json));
}
std::string f_function(const MaterialParams<double>& p) {
  return std::string(term(p.fresnel).glsl);
}

bool has_kd(const MaterialParams<double>& p) {
  return p.kd.x != 0 || p.kd.y != 0 || p.kd.z != 0;
}

std::string vec3_literal(const Rgb<double>& c) {
  if (c.x == c.y && c.y == c.z) return "vec3(" + literal(c.x) + ")";
  return "vec3(" + literal(c.x) + ", " + literal(c.y) + ", " + literal(c.z) + ")";
}

// How the material function reads its parameters.
enum class Access { baked, block, explorer };

// suffix: a further lobe's parameter names end in it ("_2": ks_2, alpha_2, eta_2, ...), in the
// uniform block and among the Explorer's parameters.
struct Params {
  Access access;
  std::string instance;  // uniform-block instance name
  const MaterialParams<double>* p;
  std::string suffix;
  std::string kd() const {
    return access == Access::baked   ? vec3_literal(p->kd)
           : access == Access::block ? instance + ".kd.xyz"
                                     : "kd";
  }
  std::string ks() const {
    return access == Access::baked   ? vec3_literal(p->ks)
           : access == Access::block ? instance + ".ks" + suffix + ".xyz"
                                     : "ks" + suffix;
  }
  std::string alpha_x() const {
    return access == Access::baked   ? literal(p->alpha_x)
           : access == Access::block ? instance + ".alpha" + suffix + ".x"
                                     : (p->isotropic() ? "alpha" : "alpha_x") + suffix;
  }
  std::string alpha_y() const {
    return access == Access::baked   ? literal(p->alpha_y)
           : access == Access::block ? instance + ".alpha" + suffix + ".y"
                                     : (p->isotropic() ? "alpha" : "alpha_y") + suffix;
  }
  std::string gaussian_k() const {
    return access == Access::baked   ? literal(p->gaussian_k)
           : access == Access::block ? instance + ".alpha" + suffix + ".z"
                                     : "bk_gaussian_d_norm(alpha" + suffix + ")";
  }
  /// A Fresnel parameter by its table name (ParamSpec::json, model.hpp): a literal, the block's
  /// field of that name, or the Explorer's parameter of that name.
  std::string fresnel_param(std::string_view json) const {
    const std::string name(json);
    const Rgb<double>* v = p->colour(json);
    if (!v) throw std::logic_error("codegen: no GLSL access for Fresnel parameter " + name);
    return access == Access::baked   ? vec3_literal(*v)
           : access == Access::block ? instance + "." + name + suffix + ".xyz"
                                     : name + suffix;
  }
};

void need_material(Emitter& e, const MaterialParams<double>& p) {
  for (const auto& f : used_functions(p)) e.need(f);
}

// The function fn of one lobe p (with the material's kd when p has it); `more` are the further
// lobes' functions, added to f.
std::string lobe_body(const std::string& title, const MaterialParams<double>& p,
                      const std::string& fn, const Params& q,
                      const std::vector<std::string>& more = {}) {
  std::ostringstream o;
  o << "// " << comment_text(title) << ": " << describe(p) << "\n";
  o << "vec3 " << fn << "(vec3 wi, vec3 wo) {\n";
  if (p.model == Model::lambert) {
    o << "  return bk_lambert(" << q.kd() << ", wi, wo);\n}\n";
    return o.str();
  }
  o << "  bk_half_vector_t g = bk_half_vector(wi, wo);\n  if (!g.valid) return vec3(0.0);\n";
  // every call from the table entries (model.hpp): their GLSL twins and parameters
  const auto& dist = term(p.distribution);
  // an anisotropic D takes (alpha_x, alpha_y); the notes' isotropic Gaussian (alpha, its k)
  o << "  float D = " << dist.glsl << "(g.h, " << q.alpha_x() << ", "
    << (dist.anisotropic ? q.alpha_y() : q.gaussian_k()) << ");\n";
  o << "  float G = " << g_function(p) << "(wi, wo, g.h";
  if (term(p.masking).smith)  // the V-cavity reads no microfacet parameter
    o << ", " << q.alpha_x() << ", " << q.alpha_y();
  o << ");\n";
  const auto& fresnel = term(p.fresnel);
  if (fresnel.glsl.empty()) {  // none
    o << "  vec3 F = vec3(1.0);\n";
  } else {
    // an entry with the cosine option (Schlick) reads the cosine the material names; the
    // others the half-vector cosine wi.h
    o << "  vec3 F = " << fresnel.glsl << "("
      << (fresnel.cosine_option ? term(p.schlick_cosine).glsl : "g.cos_d");
    for (const ParamSpec* spec : fresnel.params)
      if (spec) o << ", " << q.fresnel_param(spec->json);
    o << ");\n";
  }
  o << "  vec3 f = " << q.ks() << " * F * (D * G / ("
    << literal(denominator_constant<double>(p.denominator)) << " * g.cos_i * g.cos_o));\n";
  if (has_kd(p)) o << "  f += " << q.kd() << " * 0.318309886;\n";
  for (const std::string& l : more) o << "  f += " << l << "(wi, wo);\n";
  o << "  return f;\n}\n";
  return o.str();
}

// The suffix of lobe i's parameters (0: none; 1: "_2", ...).
std::string lobe_suffix(std::size_t i) {
  return i == 0 ? "" : "_" + std::to_string(i + 1);
}

// A material's function fn: each further lobe i (i >= 1) as fn_lobe<i+1> with its parameters
// suffixed, then fn, the first lobe with the diffuse term, adding them.
std::string material_body(const Material& m, const std::string& fn, Params q) {
  std::ostringstream o;
  std::vector<std::string> more;
  for (std::size_t i = 0; i < m.lobes.size(); ++i) {
    const std::string name = fn + "_lobe" + std::to_string(i + 2);
    Params ql = q;
    ql.p = &m.lobes[i];
    ql.suffix = lobe_suffix(i + 1);
    o << lobe_body(m.name + ", lobe " + std::to_string(i + 2), m.lobes[i], name, ql) << "\n";
    more.push_back(name);
  }
  q.p = &m.params;
  o << lobe_body(m.name, m.params, fn, q, more);
  return o.str();
}

std::string world_wrapper(const std::string& fn) {
  return "// " + fn +
         " in world space: L toward the light, V toward the viewer, N, T, B an orthonormal frame\n"
         "vec3 " +
         fn +
         "_world(vec3 L, vec3 V, vec3 N, vec3 T, vec3 B) {\n"
         "  return " +
         fn +
         "(vec3(dot(L, T), dot(L, B), dot(L, N)), vec3(dot(V, T), dot(V, B), dot(V, N)));\n}\n";
}

struct Field {
  std::string name;
  Rgb<double> value;
  double w;
};

// The uniform block's fields: kd, then each lobe's (names suffixed from the second lobe on).
std::vector<Field> block_fields(const Material& m) {
  std::vector<Field> f;
  const MaterialParams<double>& p0 = m.params;
  if (p0.model == Model::lambert || has_kd(p0)) f.push_back({"kd", p0.kd, 0});
  if (p0.model == Model::lambert) return f;
  const std::vector<MaterialParams<double>> lobes = lobes_of(m);
  for (std::size_t i = 0; i < lobes.size(); ++i) {
    const MaterialParams<double>& p = lobes[i];
    const std::string sx = lobe_suffix(i);
    f.push_back({"ks" + sx, p.ks, 0});
    f.push_back({"alpha" + sx, {p.alpha_x, p.alpha_y, p.gaussian_k}, 0});
    for (const ParamSpec* spec : term(p.fresnel).params)  // the Fresnel entry's parameters
      if (spec) f.push_back({std::string(spec->json) + sx, *p.colour(spec->json), 0});
  }
  return f;
}

std::string header(const Options& o) {
  std::string h;
  if (o.version_line) {
    switch (o.target) {
      case Target::glsl330:
        h += "#version 330 core\n";
        break;
      case Target::glsl450:
        h += "#version 450 core\n";
        break;
      case Target::es300:
        h += "#version 300 es\n";
        break;
    }
  }
  if (o.target == Target::es300) h += "precision highp float;\nprecision highp int;\n";
  return h;
}

}  // namespace

std::string to_string(Target t) {
  return t == Target::glsl330 ? "330" : t == Target::glsl450 ? "450" : "es300";
}

Target target_from_string(const std::string& s) {
  if (s == "330") return Target::glsl330;
  if (s == "450") return Target::glsl450;
  if (s == "es300") return Target::es300;
  throw std::invalid_argument("unknown GLSL target \"" + s + "\" (330 | 450 | es300)");
}

Interface interface_from_string(const std::string& s) {
  if (s == "baked") return Interface::baked;
  if (s == "uniforms") return Interface::uniforms;
  throw std::invalid_argument("unknown interface \"" + s + "\" (baked | uniforms)");
}

std::string comment_text(const std::string& s) {
  std::string out = s;
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  return out;
}

std::string literal(double v) {
  std::string s = core::format_number(v, 9);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  const auto e = s.find('e');
  if (e != std::string::npos && s.find('.') == std::string::npos) s.insert(e, ".0");
  return s;
}

std::string entry_point(const Material& m) {
  std::string s = "bk_";
  for (char c : m.name) s += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  if (s == "bk_") s += "material";
  return s;
}

std::string uniform_block_name(const Material& m) {
  return entry_point(m) + "_block";
}

std::set<std::string> used_functions(const MaterialParams<double>& p) {
  if (p.model == Model::lambert) return {"bk_lambert"};
  std::set<std::string> s{"bk_half_vector", d_function(p), g_function(p)};
  if (const std::string f = f_function(p); !f.empty()) s.insert(f);
  return s;
}

std::string generate_library(const std::vector<Material>& materials, const Options& o) {
  std::ostringstream out;
  out << header(o);
  out << "// Generated by brdfkit " << BRDFKIT_VERSION_STRING << " (GLSL " << to_string(o.target)
      << ", " << (o.interface == Interface::baked ? "baked" : "uniforms")
      << "): local frame, z = normal; wi toward the light, wo toward the viewer; f excludes the "
         "cosine.\n\n";
  Emitter e;
  for (const auto& m : materials)
    for (const MaterialParams<double>& l : lobes_of(m)) need_material(e, l);
  std::ostringstream mats;
  int binding = o.first_binding;
  std::set<std::string> names;
  for (const auto& m : materials) {
    const std::string fn = entry_point(m);
    if (!names.insert(fn).second)
      throw std::invalid_argument("two materials share the GLSL name " + fn);
    Params q{o.interface == Interface::baked ? Access::baked : Access::block, fn + "_u", &m.params,
             ""};
    if (o.interface == Interface::uniforms) {
      if (o.target == Target::glsl450) {
        // `set` exists only in Vulkan GLSL (GL_KHR_vulkan_glsl, which defines VULKAN); a GL 4.5
        // driver rejects it, so one source serves both
        mats << "#ifdef VULKAN\nlayout(std140, set = 0, binding = " << binding
             << ")\n#else\nlayout(std140, binding = " << binding << ")\n#endif\n";
        ++binding;
      } else {
        mats << "layout(std140)\n";
      }
      mats << "uniform " << uniform_block_name(m) << " {\n";
      for (const auto& f : block_fields(m)) mats << "  vec4 " << f.name << ";\n";
      mats << "} " << fn << "_u;\n\n";
    }
    mats << material_body(m, fn, q) << "\n" << world_wrapper(fn) << "\n";
  }
  out << e.str() << mats.str();
  return out.str();
}

std::vector<float> uniform_block(const Material& m) {
  std::vector<float> v;
  for (const auto& f : block_fields(m)) {
    v.push_back(static_cast<float>(f.value.x));
    v.push_back(static_cast<float>(f.value.y));
    v.push_back(static_cast<float>(f.value.z));
    v.push_back(0.0f);
  }
  return v;
}

std::string generate_brdf_explorer(const Material& m) {
  const MaterialParams<double>& p = m.params;
  const std::vector<MaterialParams<double>> lobes = lobes_of(m);
  std::ostringstream o;
  o << "analytic\n\n# Generated by brdfkit " << BRDFKIT_VERSION_STRING << ": "
    << comment_text(m.name) << ", " << comment_text(describe(m))
    << "\n# brdfkit conventions: f excludes the cosine; L = wi, V = wo; X, Y = tangent, "
       "bitangent.\n";
  // the Explorer reads each number into a float: 9 significant digits give that float back
  auto num = [](double v) { return core::format_number(v, 9); };
  std::vector<std::string_view> norms;  // GLSL functions of a normalisation from alpha
  for (const MaterialParams<double>& l : lobes)
    if (l.model == Model::cook_torrance && !term(l.distribution).glsl_norm_from_alpha.empty())
      norms.push_back(term(l.distribution).glsl_norm_from_alpha);
  const bool norm_from_alpha = !norms.empty();
  if (p.model == Model::cook_torrance)
    o << "# alpha sliders span brdfkit's whole range [" << num(kMinAlpha) << ", " << num(kMaxAlpha)
      << "] (the Explorer's sliders are linear: type small values)."
      << (norm_from_alpha
              ? " A normalisation that depends on alpha (the Gaussian's k) is computed from "
                "alpha in the shader."
              : "")
      << "\n";
  if (lobes.size() > 1)
    o << "# " << lobes.size()
      << " specular lobes: the second lobe's parameters end in _2, the third's in _3, ...\n";
  o << "\n::begin parameters\n";
  auto color = [&](const std::string& n, const Rgb<double>& c) {
    o << "color " << n << " " << num(c.x) << " " << num(c.y) << " " << num(c.z) << "\n";
  };
  auto slider = [&](const std::string& n, double v) {
    o << "float " << n << " " << num(kMinAlpha) << " " << num(kMaxAlpha) << " " << num(v) << "\n";
  };
  if (p.model == Model::lambert || has_kd(p)) color("kd", p.kd);
  if (p.model == Model::cook_torrance)
    for (std::size_t i = 0; i < lobes.size(); ++i) {
      const MaterialParams<double>& l = lobes[i];
      const std::string sx = lobe_suffix(i);
      color("ks" + sx, l.ks);
      if (l.isotropic()) {
        slider("alpha" + sx, l.alpha_x);
      } else {
        slider("alpha_x" + sx, l.alpha_x);
        slider("alpha_y" + sx, l.alpha_y);
      }
      for (const ParamSpec* spec : term(l.fresnel).params)
        if (spec) color(std::string(spec->json) + sx, *l.colour(spec->json));
    }
  o << "::end parameters\n\n::begin shader\n";
  Emitter e;
  for (const MaterialParams<double>& l : lobes) need_material(e, l);
  for (std::string_view n : norms) e.need(std::string(n));
  o << e.str();
  Params q{Access::explorer, "", &p, ""};
  o << material_body(m, "bk_brdf", q) << "\n";
  o << "vec3 BRDF(vec3 L, vec3 V, vec3 N, vec3 X, vec3 Y) {\n"
       "  return bk_brdf(vec3(dot(L, X), dot(L, Y), dot(L, N)), vec3(dot(V, X), dot(V, Y), dot(V, "
       "N)));\n}\n";
  o << "::end shader\n";
  return o.str();
}

}  // namespace brdfkit::glsl
