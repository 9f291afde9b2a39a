#include "brdfkit/brdf/material.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "brdfkit/core/error.hpp"
#include "brdfkit/core/json_reader.hpp"

namespace brdfkit {
namespace {

using json = nlohmann::json;
using core::fmt;
using core::Reader;
using core::type_name;

constexpr double kInf = 1e300;

}  // namespace

std::string to_string(Model v) {
  return v == Model::lambert ? "lambert" : "cook_torrance";
}
std::string to_string(Distribution v) {
  return v == Distribution::beckmann ? "beckmann" : "gaussian";
}
std::string to_string(Masking v) {
  switch (v) {
    case Masking::v_cavity:
      return "v_cavity";
    case Masking::smith_separable:
      return "smith_separable";
    default:
      return "smith_correlated";
  }
}
std::string to_string(SmithForm v) {
  return v == SmithForm::exact ? "exact" : "rational";
}
std::string to_string(FresnelType v) {
  switch (v) {
    case FresnelType::none:
      return "none";
    case FresnelType::dielectric:
      return "dielectric";
    case FresnelType::conductor:
      return "conductor";
    default:
      return "schlick";
  }
}
std::string to_string(SchlickCosine v) {
  return v == SchlickCosine::h_dot_wi ? "h_dot_wi" : "n_dot_wo";
}
std::string to_string(Denominator v) {
  return v == Denominator::four ? "4" : "pi";
}

std::string describe(const MaterialParams<double>& p) {
  if (p.model == Model::lambert) return "lambert";
  std::string s = "cook_torrance " + to_string(p.distribution) + " " + to_string(p.masking);
  if (p.masking != Masking::v_cavity) s += " (" + to_string(p.smith_form) + ")";
  s += ", " + to_string(p.fresnel) + " Fresnel";
  if (p.fresnel == FresnelType::schlick) s += " at " + to_string(p.schlick_cosine);
  s += ", denominator " + to_string(p.denominator);
  return s;
}

void validate(const MaterialParams<double>& p) {
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  auto finite3 = [](const Rgb<double>& c) {
    return std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z);
  };
  if (!finite3(p.kd) || p.kd.x < 0 || p.kd.y < 0 || p.kd.z < 0)
    bad("kd must be finite and >= 0 in every channel");
  if (p.model == Model::lambert) return;
  if (!finite3(p.ks) || p.ks.x < 0 || p.ks.y < 0 || p.ks.z < 0)
    bad("ks must be finite and >= 0 in every channel");
  for (double a : {p.alpha_x, p.alpha_y})
    if (!(a >= kMinAlpha && a <= kMaxAlpha)) bad("alpha " + fmt(a) + " is outside [1e-4, 100]");
  if (p.distribution == Distribution::gaussian && p.alpha_x != p.alpha_y)
    bad("the Gaussian distribution is isotropic: alpha_x must equal alpha_y");
  if (p.fresnel == FresnelType::dielectric || p.fresnel == FresnelType::conductor) {
    if (!finite3(p.eta) || !(p.eta.x > 0 && p.eta.y > 0 && p.eta.z > 0))
      bad("eta must be finite and > 0 in every channel");
  }
  if (p.fresnel == FresnelType::conductor) {
    if (!finite3(p.k) || p.k.x < 0 || p.k.y < 0 || p.k.z < 0)
      bad("k must be finite and >= 0 in every channel");
  }
  if (p.fresnel == FresnelType::schlick) {
    for (int i = 0; i < 3; ++i)
      if (!(p.f0[i] >= 0 && p.f0[i] <= 1)) bad("f0 must be in [0, 1] in every channel");
  }
}

Material material_from_json(const nlohmann::json& j, const std::string& source) {
  Reader r(j, source, "");
  Material m;
  MaterialParams<double>& p = m.params;
  if (r.has("name")) {
    if (!j.at("name").is_string())
      r.fail("name", "expected a string, found " + type_name(j.at("name")));
    m.name = j.at("name").get<std::string>();
    // a name is written into shader identifiers, report lines and measured-file headers
    for (unsigned char c : m.name)
      if (c < 0x20 || c == 0x7f)
        r.fail("name", "expected a name on one line, found a control character");
  } else {
    m.name = std::filesystem::path(source).stem().string();
  }
  if (r.has("description")) {
    if (!j.at("description").is_string())
      r.fail("description", "expected a string, found " + type_name(j.at("description")));
    m.description = j.at("description").get<std::string>();
  }
  if (r.has("fit")) {
    if (!j.at("fit").is_object())
      r.fail("fit", "expected an object, found " + type_name(j.at("fit")));
    m.fit = j.at("fit");
  }
  const std::string model = r.string("model", {"lambert", "cook_torrance"});
  p.model = model == "lambert" ? Model::lambert : Model::cook_torrance;
  p.kd = Rgb<double>(0);
  if (p.model == Model::lambert) {
    p.kd = r.rgb("kd", 0, kInf, false, ">= 0");
    p.ks = Rgb<double>(0);
    r.reject_unknown();
    return m;
  }
  if (r.has("kd")) p.kd = r.rgb("kd", 0, kInf, false, ">= 0");
  p.ks = r.has("ks") ? r.rgb("ks", 0, kInf, false, ">= 0") : Rgb<double>(1);

  p.distribution = r.string("distribution", {"beckmann", "gaussian"}) == "beckmann"
                       ? Distribution::beckmann
                       : Distribution::gaussian;
  const char* alpha_range = "in [1e-4, 100]";
  const bool iso = r.has("alpha");
  const bool aniso = r.has("alpha_x") || r.has("alpha_y");
  if (iso && aniso)
    r.fail("alpha", "give either \"alpha\" or \"alpha_x\" and \"alpha_y\", not both");
  if (iso) {
    p.alpha_x = p.alpha_y = r.number("alpha", kMinAlpha, kMaxAlpha, false, alpha_range);
  } else if (aniso) {
    if (p.distribution == Distribution::gaussian)
      r.fail("alpha_x", "the Gaussian distribution is isotropic: give \"alpha\"");
    p.alpha_x = r.number("alpha_x", kMinAlpha, kMaxAlpha, false, alpha_range);
    p.alpha_y = r.number("alpha_y", kMinAlpha, kMaxAlpha, false, alpha_range);
  } else {
    r.at("alpha");  // reports it missing
  }

  const std::string masking =
      r.string("masking", {"v_cavity", "smith_separable", "smith_correlated"});
  p.masking = masking == "v_cavity"          ? Masking::v_cavity
              : masking == "smith_separable" ? Masking::smith_separable
                                             : Masking::smith_correlated;
  if (r.has("smith_form")) {
    if (p.masking == Masking::v_cavity)
      r.fail("smith_form", "only meaningful with a Smith masking");
    p.smith_form = r.string("smith_form", {"exact", "rational"}) == "exact" ? SmithForm::exact
                                                                            : SmithForm::rational;
  }

  {
    Reader f(r.at("fresnel"), source, "fresnel");
    const std::string type = f.string("type", {"dielectric", "conductor", "schlick", "none"});
    if (type == "dielectric") {
      p.fresnel = FresnelType::dielectric;
      p.eta = f.rgb("eta", 0, kInf, true, "> 0");
    } else if (type == "conductor") {
      p.fresnel = FresnelType::conductor;
      p.eta = f.rgb("eta", 0, kInf, true, "> 0");
      p.k = f.rgb("k", 0, kInf, false, ">= 0");
    } else if (type == "schlick") {
      p.fresnel = FresnelType::schlick;
      const bool has_f0 = f.has("f0"), has_eta = f.has("eta");
      if (has_f0 == has_eta)
        f.fail("f0", "give exactly one of \"f0\" and \"eta\" (f0 from n1 = 1, n2 = eta)");
      if (has_f0) {
        p.f0 = f.rgb("f0", 0, 1, false, "in [0, 1]");
      } else {
        const Rgb<double> eta = f.rgb("eta", 0, kInf, true, "> 0");
        for (int i = 0; i < 3; ++i) p.f0[i] = schlick_f0_from_ior(1.0, eta[i]);
      }
      p.schlick_cosine = SchlickCosine::h_dot_wi;
      if (f.has("cosine"))
        p.schlick_cosine = f.string("cosine", {"h_dot_wi", "n_dot_wo"}) == "h_dot_wi"
                               ? SchlickCosine::h_dot_wi
                               : SchlickCosine::n_dot_wo;
    } else {
      p.fresnel = FresnelType::none;
    }
    f.reject_unknown();
  }

  p.denominator = Denominator::four;
  if (r.has("denominator")) {
    const json& d = j.at("denominator");
    if (d.is_number() && d.get<double>() == 4.0) {
      p.denominator = Denominator::four;
    } else if (d.is_string() && (d == "4" || d == "pi")) {
      p.denominator = d == "4" ? Denominator::four : Denominator::pi;
    } else {
      r.fail("denominator", "expected \"4\" or \"pi\", found " + type_name(d));
    }
  }
  r.reject_unknown();
  update_derived(p);
  return m;
}

Material parse_material(std::string_view text, const std::string& source) {
  return material_from_json(core::parse_json(text, source), source);
}

Material load_material(const std::filesystem::path& file) {
  return parse_material(core::read_input_file(file), file.string());
}

nlohmann::json material_to_json(const Material& m) {
  const MaterialParams<double>& p = m.params;
  auto rgb = [](const Rgb<double>& c) { return json::array({c.x, c.y, c.z}); };
  json j;
  j["name"] = m.name;
  if (!m.description.empty()) j["description"] = m.description;
  j["model"] = to_string(p.model);
  j["kd"] = rgb(p.kd);
  if (p.model == Model::cook_torrance) {
    j["ks"] = rgb(p.ks);
    j["distribution"] = to_string(p.distribution);
    if (p.alpha_x == p.alpha_y) {
      j["alpha"] = p.alpha_x;
    } else {
      j["alpha_x"] = p.alpha_x;
      j["alpha_y"] = p.alpha_y;
    }
    j["masking"] = to_string(p.masking);
    if (p.masking != Masking::v_cavity) j["smith_form"] = to_string(p.smith_form);
    json f;
    f["type"] = to_string(p.fresnel);
    if (p.fresnel == FresnelType::dielectric || p.fresnel == FresnelType::conductor)
      f["eta"] = rgb(p.eta);
    if (p.fresnel == FresnelType::conductor) f["k"] = rgb(p.k);
    if (p.fresnel == FresnelType::schlick) {
      f["f0"] = rgb(p.f0);
      f["cosine"] = to_string(p.schlick_cosine);
    }
    j["fresnel"] = f;
    j["denominator"] = to_string(p.denominator);
  }
  if (!m.fit.is_null()) j["fit"] = m.fit;
  return j;
}

}  // namespace brdfkit
