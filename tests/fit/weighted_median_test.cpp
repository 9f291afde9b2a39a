// weighted_median (fit.hpp), the median behind Metrics::log_ratio_floor, against the definition
// computed the plain way: sort every (y, w) pair, then scan to the first cumulative weight that
// reaches half the total. Weights are small integers, so every partial sum is exact and the two
// must agree to the bit whatever order they add in; the y values repeat, so ties are exercised.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <utility>
#include <vector>

#include "brdfkit/fit/fit.hpp"

namespace {

using Pairs = std::vector<std::pair<double, double>>;

double by_sorting(Pairs v, double wsum) {
  std::sort(v.begin(), v.end());
  double cum = 0, median = 0;
  for (const auto& [y, w] : v) {
    cum += w;
    median = y;
    if (cum >= 0.5 * wsum) break;
  }
  return median;
}

double total(const Pairs& v) {
  double s = 0;
  for (const auto& p : v) s += p.second;
  return s;
}

TEST(WeightedMedian, IsTheSortedScansAnswer) {
  std::mt19937_64 rng(7);
  // sizes below, at and far above the 64 where the search stops halving and sorts the rest
  for (std::size_t n : {1u, 2u, 3u, 63u, 64u, 65u, 66u, 1000u, 4097u, 100000u}) {
    for (int trial = 0; trial < 20; ++trial) {
      Pairs v(n);
      // few distinct values (ties) in half the trials, many in the others
      std::uniform_int_distribution<int> value(0, trial % 2 ? 9 : 1000000);
      std::uniform_int_distribution<int> weight(0, trial % 3 == 0 ? 1 : 5);  // zeros among them
      for (auto& p : v) p = {value(rng) * 0.125, weight(rng)};
      const double wsum = total(v);
      const double want = by_sorting(v, wsum);
      Pairs w = v;
      EXPECT_EQ(brdfkit::fit::weighted_median(w, wsum), want) << "n " << n << ", trial " << trial;
      // the search only reorders the pairs
      std::sort(v.begin(), v.end());
      std::sort(w.begin(), w.end());
      EXPECT_EQ(v, w);
    }
  }
}

TEST(WeightedMedian, OneHeavySampleIsTheMedian) {
  // 99,999 light samples and one holding 60% of the weight: the median is that one's value,
  // wherever it sits in the order
  for (double heavy : {-1.0, 0.5, 2e6}) {
    Pairs v;
    for (int i = 0; i < 99999; ++i) v.push_back({static_cast<double>(i), 1});
    v.push_back({heavy, 150000});
    EXPECT_EQ(brdfkit::fit::weighted_median(v, total(v)), heavy);
  }
}

TEST(WeightedMedian, EmptyIsZero) {
  Pairs v;
  EXPECT_EQ(brdfkit::fit::weighted_median(v, 0), 0);
}

}  // namespace
