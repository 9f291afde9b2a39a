// Property checks on measured data. A table is not an analytic model: its energy integral is a
// quadrature over the measured directions, and reciprocity and isotropy can only be tested where
// the data holds both members of a pair. Directions that break energy conservation are listed,
// not averaged away.
#pragma once

#include <vector>

#include "brdfkit/measured/merl.hpp"
#include "brdfkit/measured/table.hpp"
#include "brdfkit/montecarlo/checks.hpp"

namespace brdfkit::measured {

struct TableCheckOptions {
  /// Family-wise false-alarm rate of the reciprocity and isotropy tests, whose noise is
  /// estimated from the pairs themselves.
  double significance = 0.01;
  /// The smallest relative difference of a pair the tests look at: a pair's noise is taken as
  /// at least this, so that noise-free data (rounding alone) is not a finding.
  double pair_resolution = 1e-6;
  /// Allowance above 1 for the energy quadrature over scattered directions (1-degree Voronoi
  /// cells; the hemisphere outside the measured directions is not extrapolated).
  double energy_allowance = 0.02;
  double match_tolerance_deg = 0.5;  ///< how close two directions must be to form a pair
  montecarlo::CheckOptions mc;       ///< for MERL tables (Monte Carlo energy on the lookup)
};

/// Energy at one measured incidence direction.
struct IncidenceEnergy {
  double theta_deg = 0, phi_deg = 0;
  Rgb<double> energy{0};
  Rgb<double> sigma{0};  ///< standard error of energy from the samples' noise (0: not known)
  Rgb<double> lower{0};  ///< the lower bound: each cell at sqrt(f x the least f of its neighbours)
  std::size_t samples = 0;
  double coverage = 0;     ///< fraction of the hemisphere's solid angle the samples stand for
  bool above_one = false;  ///< the lower bound is above 1 + allowance, beyond its interval
};

montecarlo::CheckReport check_table(const Table& t, const TableCheckOptions& o,
                                    std::vector<IncidenceEnergy>* energy = nullptr);
/// MERL: the energy check by Monte Carlo on the interpolated lookup; reciprocity and isotropy
/// hold by the format (phi_d folded, phi_h absent) and are reported as such.
montecarlo::CheckReport check_merl(const MerlBrdf& m, const TableCheckOptions& o);

}  // namespace brdfkit::measured
