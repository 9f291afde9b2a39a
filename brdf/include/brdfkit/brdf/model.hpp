// The model's vocabulary, stated once: the enums that select each term, the parameters of an
// analytic material, and one table of terms.
//
// Each entry of the table (TermTable<E>::entries, in the enum's order) names its JSON spelling,
// the GLSL twin of its C++ body, its cost class for the scene's pruning, the cheaper entry the
// pruner may try in its place, and the parameters it reads, each with the range that the JSON
// reader, validate(), the fitter and the shader sliders all take from here.
// visit(e, f) turns a runtime choice into the compile-time tag Tag<e> and calls f with it; each
// term's C++ body is an overload on its tag (cook_torrance.hpp; a Fresnel entry's, f_term, here
// beside its entry), so an entry without a body, or a dispatch site that does not handle it, does
// not compile.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

#include "brdfkit/brdf/conventions.hpp"
#include "brdfkit/fresnel/conductor.hpp"
#include "brdfkit/fresnel/dielectric.hpp"
#include "brdfkit/fresnel/f82_tint.hpp"
#include "brdfkit/fresnel/schlick.hpp"

namespace brdfkit {

enum class Model { lambert, cook_torrance };
enum class Distribution { beckmann, gaussian, ggx };
enum class Masking { v_cavity, smith_separable, smith_correlated };
/// Smith's Lambda: exact (erfc) or Walter et al. 2007's rational approximation.
enum class SmithForm { exact, rational };
enum class FresnelType { none, dielectric, conductor, schlick, f82_tint };
/// Which cosine Schlick's formula sees. h_dot_wi is the microfacet (reciprocal) choice; the
/// course notes' n_dot_wo ("V.N") makes f(wi, wo) != f(wo, wi).
enum class SchlickCosine { h_dot_wi, n_dot_wo };
enum class Denominator { four, pi };

/// The compile-time tag of one table entry: visit() calls its function with Tag<value>{}.
template <auto V>
using Tag = std::integral_constant<decltype(V), V>;

/// An interval of values: [lo, hi], or (lo, hi] when lo_open. Never contains NaN or +-Inf.
struct Range {
  double lo = 0, hi = 0;
  bool lo_open = false;
  std::string_view text;  ///< as error messages state it, e.g. "in [1e-4, 100]", "> 0"
  constexpr bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && v <= hi;  // hi is finite (kNoLimit): no Inf, no NaN
  }
};

/// Stands for "no upper limit" in a Range (finite, so that a Range is always a valid bound).
inline constexpr double kNoLimit = 1e300;

/// One parameter a term reads.
struct ParamSpec {
  std::string_view json;  ///< its key in the material JSON ("alpha", "eta", "k", "f0", ...)
  Range valid;            ///< what the JSON reader, validate() and the shader sliders accept
  /// What the fitter searches: finite, inside `valid`; narrower only where the fit needs it
  /// (the reason is in `search_note`).
  Range search;
  std::string_view search_note;
  /// Its slot in the fit's parameter vector (fit/include/brdfkit/fit/layout.hpp): the slot's
  /// name, or the prefix of its slots (kd_r, kd_g, kd_b; log_alpha_x, log_alpha_y);
  /// tests/fit/layout_test.cpp holds the two together.
  std::string_view fit_slot;
};

inline constexpr ParamSpec kKdParam{"kd",
                                    {0, kNoLimit, false, ">= 0"},
                                    {0, 10, false, "in [0, 10]"},
                                    "an albedo of 10 is 10x brighter than white",
                                    "kd"};
inline constexpr ParamSpec kKsParam{"ks",
                                    {0, kNoLimit, false, ">= 0"},
                                    {0, 1e3, false, "in [0, 1000]"},
                                    "ks scales D G F, which is not an albedo: 1e3 is a wide box",
                                    "ks"};
/// Smallest and largest alpha brdfkit accepts, everywhere (reader, fitter, sliders). Below 1e-4
/// the lobe is narrower than the angular resolution of a float direction near the normal;
/// above 100 every term is flat.
inline constexpr ParamSpec kAlphaParam{"alpha",
                                       {1e-4, 100, false, "in [1e-4, 100]"},
                                       {1e-4, 100, false, "in [1e-4, 100]"},
                                       "",
                                       "log_alpha"};
inline constexpr ParamSpec kDielectricEtaParam{
    "eta",
    {0, kNoLimit, true, "> 0"},
    {1.0001, 10, false, "in [1.0001, 10]"},
    "eta = 1 makes F = 0 and ks undetermined; eta < 1 (seen from inside) has total internal "
    "reflection, which no reflectance measurement of a surface needs",
    "fresnel_0"};
inline constexpr ParamSpec kConductorEtaParam{
    "eta",
    {0, kNoLimit, true, "> 0"},
    {0.01, 10, false, "in [0.01, 10]"},
    "over 380-780 nm the n of every metal in data/nk is in [0.03, 3.3]",
    "fresnel_0"};
inline constexpr ParamSpec kConductorKParam{
    "k",
    {0, kNoLimit, false, ">= 0"},
    {0, 20, false, "in [0, 20]"},
    "over 380-780 nm the k of every metal in data/nk is below 8.5",
    "fresnel_1"};
inline constexpr ParamSpec kSchlickF0Param{
    "f0", {0, 1, false, "in [0, 1]"}, {0, 1, false, "in [0, 1]"}, "", "fresnel_0"};

/// OpenPBR's F82 tint: F at mu = 1/7 over Schlick's F there (fresnel/f82_tint.hpp); 1 is
/// Schlick's curve. Above 1 is allowed (the CIE-integrated gold's green is 1.004, `brdfkit
/// metals`) where the curve stays in [0, 1], which the entry's valid_together tests.
inline constexpr ParamSpec kF82TintParam{
    "f82_tint",
    {0, kNoLimit, false, ">= 0"},
    {0, 2, false, "in [0, 2]"},
    "the metals of data/nk have tints in [0.74, 1.01]; a tint of 2 takes F above 1 for f0 > 0.1",
    "fresnel_1"};

/// The parameters a term reads, at most 2: [0, count) hold them, the rest nullptr. Iterated
/// and indexed as two pointers; `count` says at compile time which are there without comparing
/// a pointer with nullptr, which GCC's sanitizer builds do not take as a constant expression
/// (-fno-delete-null-pointer-checks lets an object lie at address 0).
struct ParamList {
  std::array<const ParamSpec*, 2> specs{};
  std::size_t count = 0;
  constexpr ParamList() = default;
  constexpr ParamList(std::initializer_list<const ParamSpec*> l) {
    for (const ParamSpec* s : l) specs[count++] = s;
  }
  constexpr const ParamSpec* operator[](std::size_t i) const { return specs[i]; }
  static constexpr std::size_t size() { return 2; }
  constexpr auto begin() const { return specs.begin(); }
  constexpr auto end() const { return specs.end(); }
};

/// Cost classes, for the scene's pruning and the benchmarks' grouping.
enum class Cost { free, arithmetic, exp_sqrt, special };

/// One entry of the table of terms.
template <class E>
struct Term {
  E value;
  std::string_view json;  ///< JSON spelling
  std::string_view glsl;  ///< the GLSL twin's function name; empty: inlined or none
  Cost cost;
  E cheaper;                 ///< what the pruner may try in its place (itself: nothing cheaper)
  ParamList params{};        ///< the parameters it reads (nullptr: none)
  bool anisotropic = false;  ///< distributions: takes alpha_x != alpha_y
  /// distributions: Smith's Lambda has the "rational" form (Walter et al. 2007's approximation
  /// of Beckmann's erfc form), and its exact form is erfc's, in two stages (the argument a of a
  /// direction, then the ratio of a: kLambdaHasArgument). false: the exact Lambda is closed
  /// form, a ratio in every scalar type (GGX's), and the reader refuses "rational" for it.
  bool rational_lambda = false;
  /// distributions: a visible-normal sampler of its own, which automatic sampling takes under
  /// Smith masking; false: its visible-normal sampler is another's proposal (the Gaussian takes
  /// Beckmann's, with that proposal's pdf), so D-sampling is its default
  bool visible_normals = false;
  /// distributions: whose Smith Lambda it takes, where not its own (the Gaussian takes
  /// Beckmann's, an approximation of its masking that the white-furnace check measures); the
  /// Lambda bodies are that entry's (its header's lambda_*_term overloads, which accept every
  /// distribution whose lambda_source() is theirs)
  std::optional<Distribution> lambda_of{};
  /// distributions: a normalisation computed from alpha (MaterialParams::gaussian_k, by its
  /// update_derived_term), and the GLSL function that computes it from alpha where a shader's
  /// alpha moves (the BRDF Explorer's sliders); empty: none
  std::string_view glsl_norm_from_alpha{};
  /// maskings: G from the distribution's Smith Lambda, in the material's Smith form (smith.hpp);
  /// false: it reads neither (the V-cavity: the G bodies take kUnreadDistribution)
  bool smith = false;
  /// Smith forms: the largest |G1 - G1 exact| the form makes, where it approximates the exact
  /// Lambda (Walter et al. 2007's rational fit of Beckmann's erfc form: 0.0035, the G1 check's
  /// tolerance); nonzero only for a form that needs the distribution's rational_lambda
  double g1_error = 0;
  /// Fresnel entries: the float batch may take this term from a segment table of its curve
  /// (brdf/src/segment_table.hpp) where a material has enough pairs: an exact term whose square
  /// roots and division cost more than the table's polynomial
  bool table_backed = false;
  /// Fresnel entries: whether the parameters 0 and 1, each inside its range, are valid together
  /// (else why not, in the string); nullptr: every pair is
  bool (*valid_together)(const Rgb<double>&, const Rgb<double>&, std::string&) = nullptr;
  /// Fresnel entries: reads the material's SchlickCosine (JSON "fresnel.cosine"): wi.h, or the
  /// course notes' n.wo
  bool cosine_option = false;
  /// Fresnel entries: the JSON may give "eta" in place of the parameter 0, f0 =
  /// ((1 - eta) / (1 + eta))^2 (schlick_f0_from_ior)
  bool f0_from_eta = false;
  /// Fresnel entries: a metal's exact Fresnel (complex index n + ik), which the fit CLI
  /// suggests where a lobe's ks passes 1 under a Fresnel that does not describe metals
  bool metal = false;
};

template <class E>
struct TermTable;

template <>
struct TermTable<Model> {
  static constexpr std::string_view key = "model";
  static constexpr auto entries = std::to_array<Term<Model>>({
      {Model::lambert, "lambert", "bk_lambert", Cost::free, Model::lambert, {&kKdParam}},
      {Model::cook_torrance,
       "cook_torrance",
       "",
       Cost::exp_sqrt,
       Model::lambert,
       {&kKdParam, &kKsParam}},
  });
};

template <>
struct TermTable<Distribution> {
  static constexpr std::string_view key = "distribution";
  static constexpr auto entries = std::to_array<Term<Distribution>>({
      // Walter et al. 2007, eq. 25; anisotropic as in Heitz 2014, eq. 82 (beckmann.hpp)
      {.value = Distribution::beckmann,
       .json = "beckmann",
       .glsl = "bk_beckmann_d",
       .cost = Cost::exp_sqrt,
       .cheaper = Distribution::beckmann,
       .params = {&kAlphaParam},
       .anisotropic = true,
       .rational_lambda = true,
       .visible_normals = true},
      // the course notes' k exp(-(theta_h / alpha)^2) (gaussian.hpp)
      {.value = Distribution::gaussian,
       .json = "gaussian",
       .glsl = "bk_gaussian_d",
       .cost = Cost::special,
       .cheaper = Distribution::gaussian,
       .params = {&kAlphaParam},
       .anisotropic = false,
       .rational_lambda = true,
       .visible_normals = false,
       .lambda_of = Distribution::beckmann,
       .glsl_norm_from_alpha = "bk_gaussian_d_norm"},
      // Trowbridge-Reitz: Walter et al. 2007, eq. 33; anisotropic as in Heitz 2014, eq. 85
      {.value = Distribution::ggx,
       .json = "ggx",
       .glsl = "bk_ggx_d",
       .cost = Cost::arithmetic,
       .cheaper = Distribution::ggx,
       .params = {&kAlphaParam},
       .anisotropic = true,
       .rational_lambda = false,
       .visible_normals = true},
  });
};

template <>
struct TermTable<Masking> {
  static constexpr std::string_view key = "masking";
  static constexpr auto entries = std::to_array<Term<Masking>>({
      // v_cavity.hpp
      {.value = Masking::v_cavity,
       .json = "v_cavity",
       .glsl = "bk_v_cavity_g",
       .cost = Cost::arithmetic,
       .cheaper = Masking::v_cavity},
      // smith.hpp
      {.value = Masking::smith_separable,
       .json = "smith_separable",
       .glsl = "bk_smith_g_separable",
       .cost = Cost::special,
       .cheaper = Masking::smith_separable,
       .smith = true},
      {.value = Masking::smith_correlated,
       .json = "smith_correlated",
       .glsl = "bk_smith_g_correlated",
       .cost = Cost::special,
       .cheaper = Masking::smith_correlated,
       .smith = true},
  });
};

template <>
struct TermTable<SmithForm> {
  static constexpr std::string_view key = "smith_form";
  // the GLSL twin of a Smith masking is its "glsl" name + "_" + the form's
  static constexpr auto entries = std::to_array<Term<SmithForm>>({
      {SmithForm::exact, "exact", "exact", Cost::special, SmithForm::rational},
      {.value = SmithForm::rational,
       .json = "rational",
       .glsl = "rational",
       .cost = Cost::arithmetic,
       .cheaper = SmithForm::rational,
       .g1_error = 0.0035},
  });
};

template <>
struct TermTable<FresnelType> {
  static constexpr std::string_view key = "fresnel.type";
  static constexpr auto entries = std::to_array<Term<FresnelType>>({
      {.value = FresnelType::none,
       .json = "none",
       .glsl = "",
       .cost = Cost::free,
       .cheaper = FresnelType::none},
      {.value = FresnelType::dielectric,
       .json = "dielectric",
       .glsl = "bk_fresnel_dielectric",
       .cost = Cost::exp_sqrt,
       .cheaper = FresnelType::schlick,
       .params = {&kDielectricEtaParam},
       .table_backed = true},
      {.value = FresnelType::conductor,
       .json = "conductor",
       .glsl = "bk_fresnel_conductor",
       .cost = Cost::special,
       .cheaper = FresnelType::schlick,
       .params = {&kConductorEtaParam, &kConductorKParam},
       .table_backed = true,
       .metal = true},
      {.value = FresnelType::schlick,
       .json = "schlick",
       .glsl = "bk_fresnel_schlick",
       .cost = Cost::arithmetic,
       .cheaper = FresnelType::schlick,
       .params = {&kSchlickF0Param},
       .cosine_option = true,
       .f0_from_eta = true},
      // OpenPBR Surface's metal Fresnel (fresnel/f82_tint.hpp); Schlick with its f0 is the
      // pruner's cheaper form, exact where the tint is 1
      {.value = FresnelType::f82_tint,
       .json = "f82_tint",
       .glsl = "bk_fresnel_f82_tint",
       .cost = Cost::arithmetic,
       .cheaper = FresnelType::schlick,
       .params = {&kSchlickF0Param, &kF82TintParam},
       .valid_together = f82_tint_curve_valid},
  });
};

/// The C++ body of each Fresnel entry above, beside it: the Fresnel term, for one channel (C = T)
/// or all three (C = Rgb<T>, written with the Rgb overloads so that Schlick's (1 - c)^5 is computed
/// once). a, b: the entry's parameters 0 and 1 (its ParamSpecs in the table, brdf/model.hpp;
/// fresnel_param() picks them from a material), which an entry with fewer ignores. cos_d = wi.h;
/// cos_o = n.wo, which only the notes' Schlick (n_dot_wo) reads. R: the conductor's range handling
/// (fresnel_conductor), which the other entries ignore.
template <ConductorRange R = ConductorRange::checked, class T, class C>
inline C f_term(Tag<FresnelType::none>, const C&, const C&, SchlickCosine, T, T) {
  return C(T(1));
}
template <ConductorRange R = ConductorRange::checked, class T, class C>
inline C f_term(Tag<FresnelType::dielectric>, const C& eta, const C&, SchlickCosine, T cos_d, T) {
  return fresnel_dielectric(cos_d, eta);
}
template <ConductorRange R = ConductorRange::checked, class T, class C>
inline C f_term(Tag<FresnelType::conductor>, const C& eta, const C& k, SchlickCosine, T cos_d, T) {
  return fresnel_conductor<T, R>(cos_d, eta, k);
}
template <ConductorRange R = ConductorRange::checked, class T, class C>
inline C f_term(Tag<FresnelType::schlick>, const C& f0, const C&, SchlickCosine cosine, T cos_d,
                T cos_o) {
  return fresnel_schlick(cosine == SchlickCosine::h_dot_wi ? cos_d : cos_o, f0);
}
template <ConductorRange R = ConductorRange::checked, class T, class C>
inline C f_term(Tag<FresnelType::f82_tint>, const C& f0, const C& tint, SchlickCosine, T cos_d, T) {
  return fresnel_f82_tint(cos_d, f0, tint);
}

/// A Fresnel entry whose body tests its parameters' range (the conductor's, fresnel_conductor:
/// eta^2 - k^2 and the like overflow float) proves here that a material's parameters are inside
/// float's range, so that the batch's float loop may skip the test (ConductorRange::proven).
template <class S>
inline bool f_params_in_float_range(Tag<FresnelType::conductor>, const Rgb<S>& eta,
                                    const Rgb<S>& k) {
  return conductor_in_float_range(eta, k);
}
/// Whether Fresnel entry F has that proof (f_params_in_float_range) for parameters of type S.
template <FresnelType F, class S>
inline constexpr bool kHasRangeTest = requires(const Rgb<S>& a) {
  f_params_in_float_range(Tag<F>{}, a, a);
};

template <>
struct TermTable<SchlickCosine> {
  static constexpr std::string_view key = "fresnel.cosine";
  static constexpr auto entries = std::to_array<Term<SchlickCosine>>({
      {SchlickCosine::h_dot_wi, "h_dot_wi", "g.cos_d", Cost::free, SchlickCosine::h_dot_wi},
      {SchlickCosine::n_dot_wo, "n_dot_wo", "g.cos_o", Cost::free, SchlickCosine::n_dot_wo},
  });
};

template <>
struct TermTable<Denominator> {
  static constexpr std::string_view key = "denominator";
  static constexpr auto entries = std::to_array<Term<Denominator>>({
      {Denominator::four, "4", "", Cost::free, Denominator::four},
      {Denominator::pi, "pi", "", Cost::free, Denominator::pi},
  });
};

namespace detail {
template <class E>
constexpr bool in_enum_order() {
  for (std::size_t i = 0; i < TermTable<E>::entries.size(); ++i)
    if (static_cast<std::size_t>(TermTable<E>::entries[i].value) != i) return false;
  return true;
}
}  // namespace detail

/// The table entry of v.
template <class E>
constexpr const Term<E>& term(E v) {
  static_assert(detail::in_enum_order<E>(), "TermTable entries must follow the enum's order");
  return TermTable<E>::entries[static_cast<std::size_t>(v)];
}

/// An enum with a table of terms.
template <class E>
concept TableTerm = requires {
  TermTable<E>::entries;
};

/// v's JSON spelling.
template <TableTerm E>
std::string to_string(E v) {
  return std::string(term(v).json);
}

/// The entry spelled s in JSON, if any.
template <class E>
constexpr std::optional<E> term_from_json(std::string_view s) {
  for (const Term<E>& t : TermTable<E>::entries)
    if (t.json == s) return t.value;
  return std::nullopt;
}

/// The distribution whose Smith Lambda bodies d takes: its entry's lambda_of, else its own.
constexpr Distribution lambda_source(Distribution d) {
  return term(d).lambda_of.value_or(d);
}

namespace detail {
/// The scene's pruner replaces a Fresnel by its entry's `cheaper` with that entry's parameter 0
/// set to F at normal incidence (render/src/analysis.cpp): a cheaper Fresnel must read f0 there.
constexpr bool cheaper_fresnels_read_f0() {
  for (const Term<FresnelType>& t : TermTable<FresnelType>::entries)
    if (t.cheaper != t.value &&
        !(term(t.cheaper).params.count > 0 && term(t.cheaper).params[0]->json == "f0"))
      return false;
  return true;
}
static_assert(cheaper_fresnels_read_f0(), "a cheaper Fresnel entry's parameter 0 must be f0");
}  // namespace detail

/// Calls f(Tag<v>{}) for the entry v: f is instantiated once per entry of the table.
/// Always inlined, and so should f be where it holds a hot loop (BRDFKIT_INLINE_LAMBDA): in code
/// compiled once per instruction set (Highway's foreach_target, brdf/src/batch.cpp), a call that
/// is not inlined runs the baseline target's code (the batch evaluator's loops, when GCC's
/// target_clones compiled them, were 4-5x slower through one).
#if defined(__GNUC__)
#define BRDFKIT_INLINE_LAMBDA __attribute__((always_inline))
#else
#define BRDFKIT_INLINE_LAMBDA
#endif
template <class E, std::size_t I = 0, class F>
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
inline decltype(auto)
visit(E v, F&& f) {
  constexpr auto& es = TermTable<E>::entries;
  if constexpr (I + 1 == es.size()) {
    return f(Tag<es[I].value>{});
  } else {
    if (v == es[I].value) return f(Tag<es[I].value>{});
    return visit<E, I + 1>(v, static_cast<F&&>(f));
  }
}

/// Every parameter of an analytic brdfkit material, templated on the scalar. An aggregate:
/// the same struct drives scalar evaluation, the batch kernels, fitting and GLSL export.
template <class T>
struct MaterialParams {
  Model model = Model::cook_torrance;
  Distribution distribution = Distribution::beckmann;
  Masking masking = Masking::smith_correlated;
  SmithForm smith_form = SmithForm::exact;
  FresnelType fresnel = FresnelType::dielectric;
  SchlickCosine schlick_cosine = SchlickCosine::h_dot_wi;
  Denominator denominator = Denominator::four;
  T alpha_x = T(0.1);   ///< Beckmann RMS slope along +x; GGX slope scale; the Gaussian's m
  T alpha_y = T(0.1);   ///< the same along +y; equal to alpha_x when isotropic
  T gaussian_k = T(0);  ///< normalisation of the Gaussian D; set by update_derived()
  Rgb<T> kd = Rgb<T>(T(0));
  Rgb<T> ks = Rgb<T>(T(1));
  Rgb<T> eta = Rgb<T>(T(1.5));     ///< dielectric or conductor index (relative to the outside)
  Rgb<T> k = Rgb<T>(T(0));         ///< conductor extinction
  Rgb<T> f0 = Rgb<T>(T(0.04));     ///< Schlick's and F82-tint's reflectance at normal incidence
  Rgb<T> f82_tint = Rgb<T>(T(1));  ///< F82-tint's tint (1: Schlick's curve)
  /// Bit i set: the Fresnel entry's parameter i (eta, k, f0, f82_tint) was given per channel, as
  /// [r, g, b], in the material JSON. It changes no value: the fitter fits such a parameter
  /// per channel and a single number as one value shared by the channels, and the JSON writer
  /// keeps the form it was given in.
  unsigned fresnel_rgb = 0;

  bool isotropic() const { return alpha_x == alpha_y; }

  /// The index of the colour a parameter spec names (ParamSpec::json: "kd", "ks", "eta", "k",
  /// "f0", "f82_tint"), for colour_at(); -1 for any other name ("alpha").
  static constexpr int colour_index(std::string_view json) {
    return json == "kd"         ? 0
           : json == "ks"       ? 1
           : json == "eta"      ? 2
           : json == "k"        ? 3
           : json == "f0"       ? 4
           : json == "f82_tint" ? 5
                                : -1;
  }
  /// The colour of index I, chosen at compile time (the hot loops' access).
  template <int I>
  constexpr const Rgb<T>& colour_at() const {
    static_assert(I >= 0 && I <= 5, "MaterialParams: no colour of that index (colour_index)");
    if constexpr (I == 0)
      return kd;
    else if constexpr (I == 1)
      return ks;
    else if constexpr (I == 2)
      return eta;
    else if constexpr (I == 3)
      return k;
    else if constexpr (I == 4)
      return f0;
    else
      return f82_tint;
  }
  /// The colour a parameter spec names; nullptr for "alpha".
  const Rgb<T>* colour(std::string_view json) const {
    switch (colour_index(json)) {
      case 0:
        return &kd;
      case 1:
        return &ks;
      case 2:
        return &eta;
      case 3:
        return &k;
      case 4:
        return &f0;
      case 5:
        return &f82_tint;
      default:
        return nullptr;
    }
  }
  Rgb<T>* colour(std::string_view json) {
    return const_cast<Rgb<T>*>(static_cast<const MaterialParams&>(*this).colour(json));
  }
};

/// The microfacet parameters the D, Lambda and G bodies read (a distribution's header holds
/// its bodies, as overloads on its tag: beckmann.hpp, gaussian.hpp, ggx.hpp).
template <class T>
struct Lobe {
  T alpha_x, alpha_y;
  T gaussian_k;  ///< the Gaussian D's normalisation (update_derived)
};
template <class T>
inline Lobe<T> lobe_of(const MaterialParams<T>& p) {
  return {p.alpha_x, p.alpha_y, p.gaussian_k};
}

/// Whether the entry's Lambda is a ratio in T (lambda_ratio_term): a closed-form exact Lambda's
/// (!rational_lambda: GGX's) and the rational form's in every type, and the erfc form in float
/// (double and Jets keep its erfc form, whose accuracy a ratio would not improve and whose Jets
/// would carry the ratio's extra products).
template <class T, Distribution D, SmithForm S>
inline constexpr bool kLambdaIsRatio =
    !term(D).rational_lambda || S == SmithForm::rational || core::narrow_range<T>;

/// Whether the ratio is the erfc form's, which splits in two stages: the argument a of the
/// direction (a square root and a division) and the ratio of a (an exp and two polynomials),
/// the entry's lambda_argument_term and lambda_ratio_of_argument_term. The batch evaluator runs
/// each stage in a loop of its own, a shorter dependency chain per iteration (bench_eval,
/// float, exact Smith + Schlick: 20.1 -> 16.0 us per 8192).
// (a function body: clang-format 14 reads `>&&` in a variable template's initialiser as an
// rvalue reference and glues the operators)
template <class T, Distribution D, SmithForm S>
constexpr bool lambda_has_argument() {
  return term(D).rational_lambda && S == SmithForm::exact && kLambdaIsRatio<T, D, S>;
}
template <class T, Distribution D, SmithForm S>
inline constexpr bool kLambdaHasArgument = lambda_has_argument<T, D, S>();

/// The distribution a body is instantiated with where it reads none (the V-cavity's G): one
/// instantiation, not one per distribution.
inline constexpr Tag<Distribution{}> kUnreadDistribution{};

/// Parameter I (0 or 1) of Fresnel entry F in p, chosen at compile time from the entry's
/// params; where the entry has no parameter I, p.f0, which its f_term ignores.
template <FresnelType F, std::size_t I, class T>
constexpr const Rgb<T>& fresnel_param(const MaterialParams<T>& p) {
  if constexpr (I >= term(F).params.count)
    return p.f0;
  else
    return p.template colour_at<MaterialParams<T>::colour_index(term(F).params[I]->json)>();
}

/// The specular denominator's constant, 4 or pi (f = ks D G F / (c cos_i cos_o)), and its
/// inverse (0.25 or 1/pi rounded once to T): the one place the two forms are spelled.
template <class T>
inline T denominator_constant(Denominator d) {
  return d == Denominator::four ? T(4) : T(core::kPi);
}
template <class T>
inline T inverse_denominator_constant(Denominator d) {
  return d == Denominator::four ? T(0.25) : T(core::kInvPi);
}

/// Whether the Fresnel entry's parameters are the same in the three channels (a dielectric with
/// one eta, Schlick with one f0, no Fresnel), so that one F serves all three: the batch
/// evaluator then computes it once per pair. A NaN parameter compares unequal.
template <class T>
inline bool fresnel_same_in_every_channel(const MaterialParams<T>& p) {
  for (const ParamSpec* s : term(p.fresnel).params)
    if (s) {
      const Rgb<T>& c = *p.colour(s->json);
      if (!(c.x == c.y && c.y == c.z)) return false;
    }
  return true;
}

/// The same material in another scalar type (double -> float for shaders, -> Jet for fits).
template <class U, class T>
inline MaterialParams<U> cast_params(const MaterialParams<T>& p) {
  auto c = [](const Rgb<T>& v) { return Rgb<U>(U(v.x), U(v.y), U(v.z)); };
  MaterialParams<U> q;
  q.model = p.model;
  q.distribution = p.distribution;
  q.masking = p.masking;
  q.smith_form = p.smith_form;
  q.fresnel = p.fresnel;
  q.schlick_cosine = p.schlick_cosine;
  q.denominator = p.denominator;
  q.alpha_x = U(p.alpha_x);
  q.alpha_y = U(p.alpha_y);
  q.gaussian_k = U(p.gaussian_k);
  q.kd = c(p.kd);
  q.ks = c(p.ks);
  q.eta = c(p.eta);
  q.k = c(p.k);
  q.f0 = c(p.f0);
  q.f82_tint = c(p.f82_tint);
  q.fresnel_rgb = p.fresnel_rgb;
  return q;
}

}  // namespace brdfkit
