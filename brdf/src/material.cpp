#include "brdfkit/brdf/material.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "brdfkit/brdf/named_metals.hpp"
#include "brdfkit/core/error.hpp"
#include "brdfkit/core/json_reader.hpp"

namespace brdfkit {
namespace {

using json = nlohmann::json;
using core::fmt;
using core::Reader;
using core::type_name;

// The entry of enum E spelled at `key`, from the table (model.hpp).
template <class E>
E read_term(Reader& r, const std::string& key) {
  std::vector<std::string_view> names;
  for (const Term<E>& t : TermTable<E>::entries) names.push_back(t.json);
  return *term_from_json<E>(r.one_of(key, names));
}

// A colour parameter, in its range (model.hpp).
Rgb<double> read_colour(Reader& r, const ParamSpec& s) {
  return r.rgb(std::string(s.json), s.valid.lo, s.valid.hi, s.valid.lo_open, s.valid.text.data());
}

}  // namespace

std::string describe(const MaterialParams<double>& p) {
  if (p.model == Model::lambert) return "lambert";
  std::string s = "cook_torrance " + to_string(p.distribution) + " " + to_string(p.masking);
  if (term(p.masking).smith) s += " (" + to_string(p.smith_form) + ")";
  s += ", " + to_string(p.fresnel) + " Fresnel";
  if (term(p.fresnel).cosine_option) s += " at " + to_string(p.schlick_cosine);
  s += ", denominator " + to_string(p.denominator);
  return s;
}

std::string describe(const Material& m) {
  std::string s = describe(m.params);
  for (std::size_t i = 0; i < m.lobes.size(); ++i)
    s += "; lobe " + std::to_string(i + 2) + ": " + describe(m.lobes[i]);
  return s;
}

// The parameters the material's terms read (model.hpp), each once.
std::vector<const ParamSpec*> active_params(const MaterialParams<double>& p) {
  std::vector<const ParamSpec*> out;
  auto add = [&](const auto& t) {
    for (const ParamSpec* s : t.params)
      if (s && std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
  };
  add(term(p.model));
  if (p.model == Model::lambert) return out;
  add(term(p.distribution));
  add(term(p.masking));
  add(term(p.fresnel));
  return out;
}

namespace {
// Whether the Fresnel entry's parameters, each in its range, are valid together (its
// valid_together column; else why not): validate() and the reader both ask.
bool fresnel_valid_together(const MaterialParams<double>& p, std::string& why) {
  const auto& t = term(p.fresnel);
  return !t.valid_together ||
         t.valid_together(*p.colour(t.params[0]->json), *p.colour(t.params[1]->json), why);
}
}  // namespace

void validate(const MaterialParams<double>& p) {
  auto bad = [](const std::string& what) { throw std::invalid_argument(what); };
  if (p.model == Model::cook_torrance && term(p.masking).smith && term(p.smith_form).g1_error > 0 &&
      !term(p.distribution).rational_lambda)
    bad("the " + to_string(p.distribution) + " distribution has no rational Smith form");
  for (const ParamSpec* s : active_params(p)) {
    const std::string name(s->json), range(s->valid.text);
    if (s == &kAlphaParam) {
      for (double a : {p.alpha_x, p.alpha_y})
        if (!s->valid.contains(a)) bad("alpha " + fmt(a) + " is not " + range);
      if (!term(p.distribution).anisotropic && p.alpha_x != p.alpha_y)
        bad("the " + to_string(p.distribution) +
            " distribution is isotropic: alpha_x must equal alpha_y");
      continue;
    }
    const Rgb<double>& c = *p.colour(s->json);
    for (int i = 0; i < 3; ++i)
      if (!s->valid.contains(c[i]))
        bad(name + " must be finite and " + range + " in every channel");
  }
  // a Fresnel entry's parameters, each in its range, may still be invalid together
  if (std::string why; p.model == Model::cook_torrance && !fresnel_valid_together(p, why)) bad(why);
}

namespace {

// The keys of one specular lobe: at the top level of a one-lobe material, or in each entry of
// "lobes".
constexpr const char* kLobeKeys[] = {"ks",      "distribution", "alpha",   "alpha_x",    "alpha_y",
                                     "masking", "smith_form",   "fresnel", "denominator"};

// Whether a Fresnel entry takes a metal by name: every parameter it reads has a value in the table
// of named metals (named_metal_value).
bool takes_named_metal(const Term<FresnelType>& t) {
  if (t.params.count == 0) return false;
  for (std::size_t i = 0; i < t.params.count; ++i)
    if (!named_metal_value(kNamedMetals[0], t.params[i])) return false;
  return true;
}

// "fresnel": {"type": ..., "material": "Au"}: the metal's parameters from the table of named
// metals (named_metals.hpp), per channel, each in its entry's range.
void read_named_metal(Reader& f, const json& name, MaterialParams<double>& p) {
  const auto& t = term(p.fresnel);
  if (!takes_named_metal(t)) {
    std::vector<std::string> ok;
    for (const auto& e : TermTable<FresnelType>::entries)
      if (takes_named_metal(e)) ok.push_back("\"" + std::string(e.json) + "\"");
    std::string list;
    for (std::size_t i = 0; i < ok.size(); ++i)
      list += (i == 0 ? "" : i + 1 == ok.size() ? " or " : ", ") + ok[i];
    f.fail("material",
           "a metal by name is a " + list + " Fresnel, not \"" + std::string(t.json) + "\"");
  }
  for (std::size_t i = 0; i < t.params.count; ++i)
    if (f.has(std::string(t.params[i]->json)))
      f.fail(std::string(t.params[i]->json),
             "give either \"material\" or the metal's parameters, not both");
  if (!name.is_string())
    f.fail("material", "expected a metal's name (a string), found " + type_name(name));
  std::string why;
  const NamedMetal* m = find_named_metal(name.get<std::string>(), why);
  if (!m) f.fail("material", why);
  for (std::size_t i = 0; i < t.params.count; ++i) {
    const ParamSpec& s = *t.params[i];
    const double* v = named_metal_value(*m, &s);
    Rgb<double>& c = *p.colour(s.json);
    for (int ch = 0; ch < 3; ++ch) {
      c[ch] = v[ch];
      if (!s.valid.contains(c[ch]))
        f.fail("material", std::string(m->name) + "'s " + std::string(s.json) + "_" + "rgb"[ch] +
                               " " + fmt(c[ch]) + " is not " + std::string(s.valid.text) +
                               " (outside the sRGB gamut, see brdfkit metals): the exact " +
                               "\"conductor\" takes this metal, or give the parameters");
    }
    p.fresnel_rgb |= 1u << i;
  }
  if (!fresnel_valid_together(p, why)) f.fail("material", std::string(m->name) + ": " + why);
}

// One specular lobe's keys from r into p (model, kd and the rest of p untouched).
/// The lobe's "fresnel" object: its type, its parameters (per channel or one number; Schlick's f0
/// from "eta" where its entry allows it, a named metal's from data/nk) and Schlick's cosine.
void read_fresnel(Reader& r, const std::string& source, MaterialParams<double>& p) {
  const json& fj = r.at("fresnel");
  Reader f(fj, source, r.path("fresnel"));
  p.fresnel = read_term<FresnelType>(f, "type");
  // which Fresnel parameters were given per channel (MaterialParams::fresnel_rgb)
  auto given_rgb = [&](std::string_view key) {
    const std::string k(key);
    return fj.contains(k) && fj.at(k).is_array();
  };
  p.fresnel_rgb = 0;
  if (f.has("material")) {
    read_named_metal(f, fj.at("material"), p);
    if (term(p.fresnel).f0_from_eta && f.has("eta"))  // Schlick's other way to f0
      f.fail("eta", "give either \"material\" or the metal's parameters, not both");
  } else if (term(p.fresnel).f0_from_eta) {
    // f0 directly, or from an index of refraction: Schlick's f0 = ((n1 - n2) / (n1 + n2))^2
    const bool has_f0 = f.has("f0"), has_eta = f.has("eta");
    if (has_f0 == has_eta)
      f.fail("f0", "give exactly one of \"f0\" and \"eta\" (f0 from n1 = 1, n2 = eta)");
    if (has_f0) {
      p.f0 = read_colour(f, kSchlickF0Param);
      p.fresnel_rgb = given_rgb("f0") ? 1u : 0u;
    } else {
      p.fresnel_rgb = given_rgb("eta") ? 1u : 0u;
      const Rgb<double> eta = read_colour(f, kDielectricEtaParam);
      for (int i = 0; i < 3; ++i) p.f0[i] = schlick_f0_from_ior(1.0, eta[i]);
    }
  } else {
    for (std::size_t i = 0; i < term(p.fresnel).params.size(); ++i)
      if (const ParamSpec* s = term(p.fresnel).params[i]) {
        *p.colour(s->json) = read_colour(f, *s);
        if (given_rgb(s->json)) p.fresnel_rgb |= 1u << i;
      }
    // parameters each in range may still be invalid together (validate() tests the same)
    if (std::string why; !fresnel_valid_together(p, why))
      f.fail(std::string(term(p.fresnel).params[1]->json), why);
  }
  if (term(p.fresnel).cosine_option) {
    p.schlick_cosine = SchlickCosine::h_dot_wi;
    if (f.has("cosine")) p.schlick_cosine = read_term<SchlickCosine>(f, "cosine");
  }
  f.reject_unknown();
}

/// "denominator": "4" (the number 4 too) or "pi"; 4 where absent.
Denominator read_denominator(Reader& r, const json& j) {
  if (!r.has("denominator")) return Denominator::four;
  const json& d = j.at("denominator");
  if (d.is_number() && d.get<double>() == 4.0)
    return Denominator::four;  // the number 4 reads as "4"
  if (!d.is_string())
    r.fail("denominator", "expected one of \"4\" | \"pi\", found " + type_name(d));
  return read_term<Denominator>(r, "denominator");
}

void read_lobe(Reader& r, const json& j, const std::string& source, MaterialParams<double>& p) {
  p.ks = r.has("ks") ? read_colour(r, kKsParam) : Rgb<double>(1);

  p.distribution = read_term<Distribution>(r, "distribution");
  const Range& alpha = kAlphaParam.valid;
  const bool iso = r.has("alpha");
  const bool aniso = r.has("alpha_x") || r.has("alpha_y");
  if (iso && aniso)
    r.fail("alpha", "give either \"alpha\" or \"alpha_x\" and \"alpha_y\", not both");
  if (iso) {
    p.alpha_x = p.alpha_y = r.number("alpha", alpha.lo, alpha.hi, alpha.lo_open, alpha.text.data());
  } else if (aniso) {
    if (!term(p.distribution).anisotropic)
      r.fail("alpha_x",
             "the " + to_string(p.distribution) + " distribution is isotropic: give \"alpha\"");
    p.alpha_x = r.number("alpha_x", alpha.lo, alpha.hi, alpha.lo_open, alpha.text.data());
    p.alpha_y = r.number("alpha_y", alpha.lo, alpha.hi, alpha.lo_open, alpha.text.data());
  } else {
    r.at("alpha");  // reports it missing
  }

  p.masking = read_term<Masking>(r, "masking");
  if (r.has("smith_form")) {
    if (!term(p.masking).smith) r.fail("smith_form", "only meaningful with a Smith masking");
    p.smith_form = read_term<SmithForm>(r, "smith_form");
    if (term(p.smith_form).g1_error > 0 && !term(p.distribution).rational_lambda)
      r.fail("smith_form", "the " + to_string(p.distribution) +
                               " distribution's Lambda is exact and closed-form: \"" +
                               to_string(p.smith_form) +
                               "\" is Walter et al.'s approximation of Beckmann's");
  }

  read_fresnel(r, source, p);

  p.denominator = read_denominator(r, j);
  update_derived(p);
}

json lobe_to_json(const MaterialParams<double>& p) {
  auto rgb = [](const Rgb<double>& c) { return json::array({c.x, c.y, c.z}); };
  json j;
  j["ks"] = rgb(p.ks);
  j["distribution"] = to_string(p.distribution);
  if (p.alpha_x == p.alpha_y) {
    j["alpha"] = p.alpha_x;
  } else {
    j["alpha_x"] = p.alpha_x;
    j["alpha_y"] = p.alpha_y;
  }
  j["masking"] = to_string(p.masking);
  if (term(p.masking).smith) j["smith_form"] = to_string(p.smith_form);
  json f;
  f["type"] = to_string(p.fresnel);
  // a parameter given per channel, or whose channels differ, as [r, g, b]; else one number
  for (std::size_t i = 0; i < term(p.fresnel).params.size(); ++i)
    if (const ParamSpec* s = term(p.fresnel).params[i]) {
      const Rgb<double>& c = *p.colour(s->json);
      const bool grey = c.x == c.y && c.x == c.z && !(p.fresnel_rgb >> i & 1u);
      f[std::string(s->json)] = grey ? json(c.x) : rgb(c);
    }
  if (term(p.fresnel).cosine_option) f["cosine"] = to_string(p.schlick_cosine);
  j["fresnel"] = f;
  j["denominator"] = to_string(p.denominator);
  return j;
}

}  // namespace

void validate(const Material& m) {
  validate(m.params);
  if (m.lobes.empty()) return;
  if (m.params.model != Model::cook_torrance)
    throw std::invalid_argument("a material with several specular lobes is a cook_torrance");
  if (m.lobes.size() + 1 > kMaxLobes)
    throw std::invalid_argument("at most " + std::to_string(kMaxLobes) + " specular lobes");
  for (std::size_t i = 0; i < m.lobes.size(); ++i) {
    const MaterialParams<double>& l = m.lobes[i];
    const std::string which = "specular lobe " + std::to_string(i + 2) + ": ";
    if (l.model != Model::cook_torrance)
      throw std::invalid_argument(which + "model must be cook_torrance");
    if (!(l.kd.x == 0 && l.kd.y == 0 && l.kd.z == 0))
      throw std::invalid_argument(which + "kd must be 0 (a material has one diffuse term)");
    try {
      validate(l);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(which + e.what());
    }
  }
}

std::vector<MaterialParams<double>> lobes_of(const Material& m) {
  std::vector<MaterialParams<double>> out{m.params};
  out.insert(out.end(), m.lobes.begin(), m.lobes.end());
  return out;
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
  p.model = read_term<Model>(r, "model");
  p.kd = Rgb<double>(0);
  if (p.model == Model::lambert) {
    p.kd = read_colour(r, kKdParam);
    p.ks = Rgb<double>(0);
    r.reject_unknown();
    return m;
  }
  if (r.has("kd")) p.kd = read_colour(r, kKdParam);

  if (!r.has("lobes")) {
    read_lobe(r, j, source, p);
    r.reject_unknown();
    return m;
  }
  // several specular lobes: every lobe's keys inside "lobes", none at the top level
  for (const char* key : kLobeKeys)
    if (j.contains(key))
      r.fail(key, "with \"lobes\", give each lobe's keys inside its entry of \"lobes\"");
  const json& lj = j.at("lobes");
  if (!lj.is_array() || lj.empty() || lj.size() > kMaxLobes)
    r.fail("lobes", "expected an array of 1 to " + std::to_string(kMaxLobes) +
                        " specular lobes, found " + type_name(lj) +
                        (lj.is_array() ? " of " + std::to_string(lj.size()) : std::string()));
  for (std::size_t i = 0; i < lj.size(); ++i) {
    const std::string prefix = "lobes[" + std::to_string(i) + "]";
    Reader lr(lj[i], source, prefix);
    MaterialParams<double> l = p;  // model and kd from the top level
    read_lobe(lr, lj[i], source, l);
    lr.reject_unknown();
    if (i == 0) {
      p = l;
    } else {
      l.kd = Rgb<double>(0);
      m.lobes.push_back(l);
    }
  }
  r.reject_unknown();
  return m;
}

Material parse_material(std::string_view text, const std::string& source) {
  return material_from_json(core::parse_json(text, source), source);
}

Material load_material(const std::filesystem::path& file) {
  return parse_material(core::read_input_file(file, core::kMaxJsonBytes, "material file"),
                        file.string());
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
    if (m.lobes.empty()) {
      j.update(lobe_to_json(p));
    } else {
      json lobes = json::array({lobe_to_json(p)});
      for (const MaterialParams<double>& l : m.lobes) lobes.push_back(lobe_to_json(l));
      j["lobes"] = lobes;
    }
  }
  if (!m.fit.is_null()) j["fit"] = m.fit;
  return j;
}

const NamedMetal* find_named_metal(std::string_view name, std::string& why) {
  std::vector<const NamedMetal*> by_element;
  std::string all;
  for (const NamedMetal& m : kNamedMetals) {
    if (m.name == name) return &m;
    if (m.name.substr(0, m.name.find('_')) == name) by_element.push_back(&m);
    all += (all.empty() ? "" : ", ") + std::string(m.name);
  }
  if (by_element.size() == 1) return by_element.front();
  if (by_element.empty()) {
    why = "unknown metal \"" + std::string(name) + "\": the metals are " + all +
          " (or the element alone, where one table has it)";
  } else {
    std::string tables;
    for (const NamedMetal* m : by_element)
      tables += (tables.empty() ? "\"" : ", \"") + std::string(m->name) + "\"";
    why = "\"" + std::string(name) + "\" has " + std::to_string(by_element.size()) +
          " tables: name one, " + tables;
  }
  return nullptr;
}

}  // namespace brdfkit
