// The theta_h x theta_d slice at a fixed phi_d (90 deg by default) of data and a fitted model:
// BRDF Explorer's "image slice" and MERL's native parameterisation, for residual images.
// theta_h runs along x on MERL's sqrt spacing (90 columns), theta_d along y (90 rows).
#pragma once

#include <functional>
#include <vector>

#include "brdfkit/brdf/material.hpp"
#include "brdfkit/measured/table.hpp"

namespace brdfkit::fit {

struct Slice {
  int width = 90, height = 90;
  double phi_d = 0;
  std::vector<Rgb<double>> data, model;  ///< row-major, row = theta_d
  std::vector<bool> valid;               ///< data available at the pixel
};

using Lookup = std::function<bool(const Vec3<double>& wi, const Vec3<double>& wo, Rgb<double>& f)>;

Slice residual_slice(const Lookup& data, const Material& model, double phi_d = 0.5 * core::kPi);

/// residual_slice() in two halves: the data's pixels (the model's left 0), then the model's.
/// The CLI looks the data up first, so that a MERL grid's 35 MB can be freed before the fit.
Slice data_slice(const Lookup& data, double phi_d = 0.5 * core::kPi);
void fill_model(Slice& s, const Material& model);

/// The valid sample nearest the query, the largest wi.wi' + wo.wo' (the lowest index among
/// equals), of those whose wi and wo are both within max_deg of the query's; false if there is
/// none. The samples are binned by direction when the lookup is made (O(N log N)); a query
/// visits the bins around its directions. The table must outlive the lookup, unchanged. At
/// most 2^32 samples.
Lookup nearest_lookup(const measured::Table& t, double max_deg = 3);

}  // namespace brdfkit::fit
