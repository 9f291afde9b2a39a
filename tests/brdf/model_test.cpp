// The table of terms (model.hpp): every entry is reachable by its JSON spelling and by visit(),
// and every reader of a parameter's range (material JSON, validate(), the fitter) uses the
// table's, at its edges.
#include "brdfkit/brdf/model.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "brdfkit/brdf/material.hpp"
#include "brdfkit/core/error.hpp"
#include "brdfkit/core/format.hpp"

namespace {

using namespace brdfkit;

template <class E>
void expect_table_consistent() {
  std::set<std::string_view> spellings;
  for (const Term<E>& t : TermTable<E>::entries) {
    EXPECT_TRUE(spellings.insert(t.json).second) << "duplicate spelling " << t.json;
    ASSERT_TRUE(term_from_json<E>(t.json).has_value()) << t.json;
    EXPECT_EQ(*term_from_json<E>(t.json), t.value) << t.json;
    EXPECT_EQ(to_string(t.value), std::string(t.json));
    // visit() hands f the tag of exactly this entry
    EXPECT_EQ(visit(t.value, [](auto tag) { return decltype(tag)::value; }), t.value) << t.json;
    EXPECT_EQ(&term(term(t.value).cheaper), &TermTable<E>::entries[std::size_t(t.cheaper)]);
  }
  EXPECT_FALSE(term_from_json<E>("no_such_term").has_value());
}

TEST(TermTable, EveryEntryRoundTripsThroughItsSpellingAndVisit) {
  expect_table_consistent<Model>();
  expect_table_consistent<Distribution>();
  expect_table_consistent<Masking>();
  expect_table_consistent<SmithForm>();
  expect_table_consistent<FresnelType>();
  expect_table_consistent<SchlickCosine>();
  expect_table_consistent<Denominator>();
}

TEST(TermTable, EveryParameterSearchBoxLiesInItsValidRange) {
  for (const ParamSpec* s : {&kKdParam, &kKsParam, &kAlphaParam, &kDielectricEtaParam,
                             &kConductorEtaParam, &kConductorKParam, &kSchlickF0Param}) {
    EXPECT_TRUE(s->valid.contains(s->search.lo)) << s->json;
    EXPECT_TRUE(s->valid.contains(s->search.hi)) << s->json;
    EXPECT_LT(s->search.lo, s->search.hi) << s->json;
    EXPECT_LT(s->search.hi, 1e6) << s->json << ": a fit's box is finite";
  }
}

TEST(Range, OpenAndClosedEndsAndNonFiniteValues) {
  const Range closed{0, 1, false, "in [0, 1]"}, open{0, 1, true, "in (0, 1]"};
  EXPECT_TRUE(closed.contains(0));
  EXPECT_FALSE(open.contains(0));
  EXPECT_TRUE(open.contains(1e-300));
  EXPECT_TRUE(closed.contains(1));
  EXPECT_FALSE(closed.contains(std::nextafter(1.0, 2.0)));
  EXPECT_FALSE(closed.contains(std::nan("")));
  const Range unbounded{0, kNoLimit, false, ">= 0"};
  EXPECT_FALSE(unbounded.contains(std::numeric_limits<double>::infinity()));
  EXPECT_TRUE(unbounded.contains(1e299));
}

// A material with one number of one parameter changed; "" when it parses, else the error.
std::string read_with(const std::string& key, double v) {
  nlohmann::json j = {{"model", "cook_torrance"},
                      {"distribution", "beckmann"},
                      {"alpha", 0.2},
                      {"masking", "smith_correlated"},
                      {"kd", 0.1},
                      {"ks", 0.5},
                      {"fresnel", {{"type", "conductor"}, {"eta", 0.2}, {"k", 3.0}}}};
  if (key == "eta" || key == "k")
    j["fresnel"][key] = v;
  else
    j[key] = v;
  try {
    const Material m = material_from_json(j, "edge.json");
    validate(m.params);
    return "";
  } catch (const core::InputError& e) {
    return e.what();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
}

// The reader accepts each range's ends and refuses the next double beyond them, for every
// parameter a material names: the same Range as validate() and the fitter.
TEST(TermTable, TheReaderUsesEveryRangeToItsLastDouble) {
  struct Case {
    std::string key;
    const ParamSpec* spec;
  };
  for (const Case& c : {Case{"alpha", &kAlphaParam}, Case{"kd", &kKdParam}, Case{"ks", &kKsParam},
                        Case{"eta", &kConductorEtaParam}, Case{"k", &kConductorKParam}}) {
    const Range& r = c.spec->valid;
    const double below = r.lo_open ? r.lo : std::nextafter(r.lo, -1e308);
    const double first = r.lo_open ? std::nextafter(r.lo, 1e308) : r.lo;
    EXPECT_EQ(read_with(c.key, first), "") << c.key;
    EXPECT_NE(read_with(c.key, below), "") << c.key << " " << below;
    EXPECT_EQ(read_with(c.key, r.hi), "") << c.key;
    if (r.hi < kNoLimit) {
      EXPECT_NE(read_with(c.key, std::nextafter(r.hi, 1e308)), "") << c.key;
    }
    EXPECT_NE(read_with(c.key, r.lo - 1), "") << c.key;
  }
}

TEST(TermTable, ValidateNamesTheParameterAndItsRange) {
  MaterialParams<double> p;
  p.fresnel = FresnelType::schlick;
  p.f0 = Rgb<double>(0.5, 1.5, 0.5);
  try {
    validate(p);
    FAIL() << "f0 = 1.5 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "f0 must be finite and in [0, 1] in every channel");
  }
  p = {};
  p.alpha_y = 0;
  try {
    validate(p);
    FAIL() << "alpha_y = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "alpha 0 is not in [1e-4, 100]");
  }
  p = {};
  p.distribution = Distribution::gaussian;
  p.alpha_y = 0.3;
  EXPECT_THROW(validate(p), std::invalid_argument);  // the Gaussian entry is isotropic
}

}  // namespace
