// The MERL BRDF database's .binary format (Matusik et al. 2003, "A Data-Driven Reflectance
// Model"), to the exact layout of MERL's reader BRDFRead.cpp:
//   3 x int32 (little-endian) dims = 90, 90, 180  (theta_h, theta_d, phi_d)
//   3 x 1,458,000 float64, planar (all R, then G, then B), phi_d fastest:
//       index = i_phi_d + 180 (i_theta_d + 90 i_theta_h)
//   stored = f / scale, scales R 1/1500, G 1.15/1500, B 1.66/1500; negative = missing.
// theta_h is indexed sqrt-wise, i = floor(sqrt(theta_h / (pi/2)) 90); theta_d and phi_d
// linearly; phi_d is folded into [0, pi) by reciprocity.
//
// Bin-centre convention (brdfkit's choice, used by the interpolating lookup and by the virtual
// gonioreflectometer that writes these files): bin i of theta_h stands for
// theta_h = ((i + 1/2) / 90)^2 pi/2, bin j of theta_d for (j + 1/2)/90 pi/2, bin k of phi_d for
// (k + 1/2)/180 pi. Nearest lookup uses MERL's own floor() indexing.
#pragma once

#include <array>
#include <filesystem>
#include <memory>
#include <utility>
#include <vector>

#include "brdfkit/brdf/brdf.hpp"
#include "brdfkit/measured/table.hpp"

namespace brdfkit::measured {

inline constexpr int kMerlThetaH = 90, kMerlThetaD = 90, kMerlPhiD = 180;
inline constexpr std::size_t kMerlSize =
    std::size_t{kMerlThetaH} * kMerlThetaD * kMerlPhiD;                // 1,458,000
inline constexpr std::size_t kMerlFileBytes = 12 + 3 * 8 * kMerlSize;  // 34,992,012
inline constexpr double kMerlScale[3] = {1.0 / 1500, 1.15 / 1500, 1.66 / 1500};

/// Rusinkiewicz half/difference angles of a direction pair (Rusinkiewicz 1998, "A New Change
/// of Variables for Efficient BRDF Representation"); phi_d in (-pi, pi].
struct HalfDiff {
  double theta_h, phi_h, theta_d, phi_d;
};
HalfDiff half_diff(const Vec3<double>& wi, const Vec3<double>& wo);
/// The pair with the given half/difference angles (phi_h = 0).
void from_half_diff(double theta_h, double theta_d, double phi_d, Vec3<double>& wi,
                    Vec3<double>& wo);

class Merl {
 public:
  Merl();  ///< all samples missing
  /// Reads a .binary file. Throws core::InputError naming the file and the byte offset.
  static Merl read(const std::filesystem::path& file);
  /// Writes atomically (temporary + rename).
  void write(const std::filesystem::path& file) const;

  static std::size_t index(int i_theta_h, int i_theta_d, int i_phi_d) {
    return static_cast<std::size_t>(i_phi_d) +
           kMerlPhiD * (static_cast<std::size_t>(i_theta_d) +
                        kMerlThetaD * static_cast<std::size_t>(i_theta_h));
  }
  /// Bin-centre angles of (i, j, k).
  static HalfDiff bin_centre(int i_theta_h, int i_theta_d, int i_phi_d);

  /// f per channel at bin (i, j, k), or false if missing (f then unchanged).
  bool at(std::size_t index, Rgb<double>& f) const;
  void set(std::size_t index, const Rgb<double>& f);
  void set_missing(std::size_t index);

  /// f(wi, wo) by MERL's floor() indexing; false if missing or below the horizon.
  bool lookup_nearest(const Vec3<double>& wi, const Vec3<double>& wo, Rgb<double>& f) const;
  /// f(wi, wo) by trilinear interpolation between bin centres (theta_h in the sqrt index
  /// domain; phi_d periodic with period pi); missing neighbours are left out and the weights
  /// renormalised; false if every neighbour is missing or a direction is below the horizon.
  bool lookup_interpolated(const Vec3<double>& wi, const Vec3<double>& wo, Rgb<double>& f) const;

  /// Every bin as a sample at its centre, with the (wi, wo) measure of the bin as weight:
  /// dwi dwo = 4 cos(theta_d) dw_d dw_h, integrated over phi_h (isotropy) and doubled for the
  /// folded phi_d.
  Table to_table(const std::string& source) const;
  /// Only the samples a fit with this cut-off keeps (fit::select_samples: valid, theta_i and
  /// theta_o at most cutoff_deg, weight > 0): to_table(source)'s, in its order, bit for bit,
  /// without the rest (a MERL fit at 80 deg keeps 909,696 of the 1.46M bins: ~57 MB less to
  /// write). Throws std::invalid_argument for a cut-off outside [0, 90].
  Table to_table(const std::string& source, double cutoff_deg) const;
  std::size_t valid_count() const;

 private:
  /// An allocator that default-initialises: its vector<double> is not filled on construction,
  /// so read() writes the 35 MB once (from the file), not twice.
  template <class T>
  struct Uninitialised : std::allocator<T> {
    using std::allocator<T>::allocator;
    template <class U>
    struct rebind {
      using other = Uninitialised<U>;
    };
    template <class U, class... A>
    void construct(U* p, A&&... a) {
      if constexpr (sizeof...(A) == 0)
        ::new (static_cast<void*>(p)) U;
      else
        ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
    }
  };
  struct Unfilled {};
  explicit Merl(Unfilled);  ///< data_ sized, its values indeterminate (read() fills it)
  Table make_table(const std::string& source, const double* cos_cutoff) const;
  /// 3 planes of stored values (f / scale), negative = missing
  std::vector<double, Uninitialised<double>> data_;
};

/// A MERL table as a Brdf (interpolated lookup, 0 where missing), for the property checks.
class MerlBrdf : public Brdf {
 public:
  MerlBrdf(Merl m, std::string name) : m_(std::move(m)), name_(std::move(name)) {}
  std::string name() const override { return name_; }
  Rgb<double> eval(const Vec3<double>& wi, const Vec3<double>& wo) const override;
  BrdfSample sample_direction(const Vec3<double>& wo, const Vec2<double>& u) const override {
    return cosine_sample_direction(wo, u);  // the default sample(), without its evaluation
  }
  const Merl& merl() const { return m_; }

 private:
  Merl m_;
  std::string name_;
};

}  // namespace brdfkit::measured
