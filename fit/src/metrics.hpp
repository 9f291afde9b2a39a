// What the fit's driver (fit.cpp) takes from metrics.cpp besides the public evaluate().
#pragma once

#include <vector>

#include "brdfkit/fit/fit.hpp"

namespace brdfkit::fit::detail {

/// The floor of the RMS log ratio: 1% of the weighted median of the data's luminance, but at
/// least 1e-3 of its mean; it depends on the data only, so a fit computes it once for all its
/// metrics.
double log_ratio_floor(const measured::Table& sel);

/// The metrics of each material on the selected samples, in one pass, with the log ratio's floor
/// `lift` (log_ratio_floor(sel)).
std::vector<Metrics> evaluate_with_floor(const measured::Table& sel,
                                         const std::vector<const Material*>& ms, double lift);
Metrics evaluate_with_floor(const measured::Table& sel, const Material& p, double lift);

}  // namespace brdfkit::fit::detail
