// MERL's .binary layout pinned by MERL's own published reader, not by brdfkit's index: the test
// re-implements BRDFRead.cpp (Matusik et al., MERL BRDF database reference code) with its own
// arithmetic -- header of 3 int32 (90, 90, 180), planes R, G, B of 90 * 90 * 360 / 2 float64,
//   ind = phi_diff_index + theta_diff_index * 360/2 + theta_half_index * 360/2 * 90,
// theta_half_index = (int) sqrt(theta_h / (pi/2) * 90 * 90), theta_diff_index =
// (int)(theta_d / (pi/2) * 90), phi_diff_index = (int)(phi_d / pi * 360/2) after phi_d += pi
// when negative, each clamped to its last bin; R x 1/1500, G x 1.15/1500, B x 1.66/1500 --
// and its Rusinkiewicz transform (Rodrigues rotations of wi by -phi_h about n, then -theta_h
// about the binormal). Nothing below calls brdfkit's indexing or its half/difference angles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "brdfkit/measured/gonio.hpp"
#include "brdfkit/measured/merl.hpp"
#include "temp.hpp"

namespace {

using namespace brdfkit;

// ---- BRDFRead.cpp, re-implemented ----
constexpr int kResThetaH = 90, kResThetaD = 90, kResPhiD = 360;  // BRDF_SAMPLING_RES_*
constexpr int kPlane = kResThetaH * kResThetaD * kResPhiD / 2;   // 1,458,000
constexpr double kRedScale = 1.0 / 1500.0, kGreenScale = 1.15 / 1500.0, kBlueScale = 1.66 / 1500.0;
constexpr double kPi = 3.14159265358979323846;

struct Angles {
  double theta_h, phi_h, theta_d, phi_d;
};

void rotate_vector(const double v[3], const double axis[3], double angle, double out[3]) {
  const double c = std::cos(angle), s = std::sin(angle);
  const double dot = (axis[0] * v[0] + axis[1] * v[1] + axis[2] * v[2]) * (1 - c);
  const double cross[3] = {axis[1] * v[2] - axis[2] * v[1], axis[2] * v[0] - axis[0] * v[2],
                           axis[0] * v[1] - axis[1] * v[0]};
  for (int k = 0; k < 3; ++k) out[k] = v[k] * c + axis[k] * dot + cross[k] * s;
}

Angles half_diff_angles(const double in[3], const double out[3]) {
  double half[3] = {(in[0] + out[0]) / 2, (in[1] + out[1]) / 2, (in[2] + out[2]) / 2};
  const double len = std::sqrt(half[0] * half[0] + half[1] * half[1] + half[2] * half[2]);
  for (double& h : half) h /= len;
  Angles a;
  a.theta_h = std::acos(half[2]);
  a.phi_h = std::atan2(half[1], half[0]);
  const double normal[3] = {0, 0, 1}, bi_normal[3] = {0, 1, 0};
  double temp[3], diff[3];
  rotate_vector(in, normal, -a.phi_h, temp);
  rotate_vector(temp, bi_normal, -a.theta_h, diff);
  a.theta_d = std::acos(diff[2]);
  a.phi_d = std::atan2(diff[1], diff[0]);
  return a;
}

int theta_half_index(double theta_h) {
  if (theta_h <= 0) return 0;
  const int i = static_cast<int>(std::sqrt(theta_h / (kPi / 2) * kResThetaH * kResThetaH));
  return std::min(std::max(i, 0), kResThetaH - 1);
}
int theta_diff_index(double theta_d) {
  const int i = static_cast<int>(theta_d / (kPi * 0.5) * kResThetaD);
  return std::min(std::max(i, 0), kResThetaD - 1);
}
int phi_diff_index(double phi_d) {
  if (phi_d < 0) phi_d += kPi;
  const int i = static_cast<int>(phi_d / kPi * kResPhiD / 2);
  return std::min(std::max(i, 0), kResPhiD / 2 - 1);
}
int merl_index(const Angles& a) {
  return phi_diff_index(a.phi_d) + theta_diff_index(a.theta_d) * kResPhiD / 2 +
         theta_half_index(a.theta_h) * kResPhiD / 2 * kResThetaD;
}
// distance of each continuous bin coordinate to its nearest bin edge (in bins): a lookup that
// close to an edge may round either way between two correct implementations
double edge_distance(const Angles& a) {
  const double u[3] = {std::sqrt(a.theta_h / (kPi / 2)) * kResThetaH,
                       a.theta_d / (kPi / 2) * kResThetaD,
                       (a.phi_d < 0 ? a.phi_d + kPi : a.phi_d) / kPi * kResPhiD / 2};
  double d = 1;
  for (double x : u) d = std::min(d, std::abs(x - std::round(x)));
  return d;
}
// ---- end of BRDFRead.cpp ----

void direction(double theta, double phi, double v[3]) {
  v[0] = std::sin(theta) * std::cos(phi), v[1] = std::sin(theta) * std::sin(phi),
  v[2] = std::cos(theta);
}

// A distinct, exactly representable stored value for every bin and channel.
double stored_value(int channel, int index) {
  return 1e7 * (channel + 1) + index;
}

void put_int32(std::string& b, std::size_t at, std::int32_t v) {
  std::memcpy(b.data() + at, &v, 4);
}
void put_double(std::string& b, std::size_t at, double v) {
  std::memcpy(b.data() + at, &v, 8);
}
double get_double(const std::string& b, std::size_t at) {
  double v;
  std::memcpy(&v, b.data() + at, 8);
  return v;
}

TEST(MerlReference, ReaderMatchesBrdfReadOnAFileBuiltByteByByte) {
  std::string bytes(12 + 3 * std::size_t{kPlane} * 8, '\0');
  put_int32(bytes, 0, 90);
  put_int32(bytes, 4, 90);
  put_int32(bytes, 8, 180);
  for (int c = 0; c < 3; ++c)
    for (int ind = 0; ind < kPlane; ++ind)
      put_double(bytes, 12 + (std::size_t{static_cast<std::size_t>(c)} * kPlane + ind) * 8,
                 stored_value(c, ind));
  const auto path = test_support::temp_path("reference.binary");
  std::ofstream(path, std::ios::binary) << bytes;
  const measured::Merl m = measured::Merl::read(path);

  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  const double scale[3] = {kRedScale, kGreenScale, kBlueScale};
  int checked = 0, near_edge = 0;
  for (int n = 0; n < 20000; ++n) {
    // BRDFRead's interface: spherical angles of the incident and outgoing directions, here
    // every fifth pair in the plane of incidence (phi_o = phi_i + pi), the goniometer's own
    const double ti = std::acos(u(rng)), to = std::acos(u(rng)), pi_ = 2 * kPi * u(rng);
    const double po = n % 5 == 0 ? pi_ + kPi : 2 * kPi * u(rng);
    double in[3], out[3];
    direction(ti, pi_, in);
    direction(to, po, out);
    const Angles a = half_diff_angles(in, out);
    if (edge_distance(a) < 1e-7) {
      ++near_edge;
      continue;
    }
    const int ind = merl_index(a);
    Rgb<double> f;
    ASSERT_TRUE(m.lookup_nearest({in[0], in[1], in[2]}, {out[0], out[1], out[2]}, f)) << n;
    for (int c = 0; c < 3; ++c)
      ASSERT_EQ(f[c], stored_value(c, ind) * scale[c])
          << "pair " << n << " channel " << c << ": theta_h " << a.theta_h << " theta_d "
          << a.theta_d << " phi_d " << a.phi_d << ", BRDFRead index " << ind
          << ", brdfkit's value is bin " << std::lround(f[c] / scale[c] - stored_value(c, 0));
    ++checked;
  }
  // the edges are a set of measure zero: only the in-plane pairs (phi_d = 0 or pi) meet them
  EXPECT_GT(checked, 15000);
  EXPECT_LT(near_edge, 20000 / 5 + 100);
  std::printf("%d pairs matched BRDFRead's index exactly, %d on a bin edge skipped\n", checked,
              near_edge);
  std::filesystem::remove(path);
}

// A BRDF written in MERL's own coordinates, different in every angle and channel, so that a
// swapped axis, plane or scale shows.
class HalfDiffBrdf : public Brdf {
 public:
  std::string name() const override { return "half_diff"; }
  static double value(int c, const Angles& a) {
    const double pd = a.phi_d < 0 ? a.phi_d + kPi : a.phi_d;
    return (c + 1) * (1 + 3 * a.theta_h + 0.7 * a.theta_d * a.theta_d + 0.2 * pd);
  }
  Rgb<double> eval(const Vec3<double>& wi, const Vec3<double>& wo) const override {
    const double in[3] = {wi.x, wi.y, wi.z}, out[3] = {wo.x, wo.y, wo.z};
    const Angles a = half_diff_angles(in, out);
    return {value(0, a), value(1, a), value(2, a)};
  }
};

TEST(MerlReference, WriterOutputDecodesByBrdfReadsArithmetic) {
  const HalfDiffBrdf f;
  const measured::Merl m = measured::measure_merl(f, measured::GonioOptions{});
  const auto path = test_support::temp_path("written.binary");
  m.write(path);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_EQ(bytes.size(), 12 + 3 * std::size_t{kPlane} * 8);
  std::int32_t dims[3];
  std::memcpy(dims, bytes.data(), 12);
  EXPECT_EQ(dims[0], 90);
  EXPECT_EQ(dims[1], 90);
  EXPECT_EQ(dims[2], 180);
  const double scale[3] = {kRedScale, kGreenScale, kBlueScale};
  int above = 0, below = 0;
  for (int i = 0; i < kResThetaH; i += 7)
    for (int j = 0; j < kResThetaD; j += 5)
      for (int k = 0; k < kResPhiD / 2; k += 11) {
        // the bin centre as brdfkit's README states it, turned into directions by the test:
        // d from (theta_d, phi_d), wi = d rotated by theta_h about the binormal, wo = the
        // mirror of wi about h
        const double uh = (i + 0.5) / kResThetaH;
        const Angles centre{uh * uh * kPi / 2, 0, (j + 0.5) / kResThetaD * kPi / 2,
                            (k + 0.5) / (kResPhiD / 2) * kPi};
        double d[3], in[3], h[3];
        direction(centre.theta_d, centre.phi_d, d);
        const double bi_normal[3] = {0, 1, 0};
        rotate_vector(d, bi_normal, centre.theta_h, in);
        direction(centre.theta_h, 0, h);
        const double ih = in[0] * h[0] + in[1] * h[1] + in[2] * h[2];
        const double out[3] = {2 * ih * h[0] - in[0], 2 * ih * h[1] - in[1], 2 * ih * h[2] - in[2]};
        // BRDFRead puts this pair in bin (i, j, k)
        const int ind = merl_index(half_diff_angles(in, out));
        ASSERT_EQ(ind, k + j * kResPhiD / 2 + i * kResPhiD / 2 * kResThetaD)
            << i << " " << j << " " << k;
        for (int c = 0; c < 3; ++c) {
          const double v =
              get_double(bytes, 12 + (std::size_t{static_cast<std::size_t>(c)} * kPlane + ind) * 8);
          if (in[2] > 0 && out[2] > 0) {
            EXPECT_NEAR(v * scale[c], HalfDiffBrdf::value(c, centre),
                        1e-9 * HalfDiffBrdf::value(c, centre))
                << "bin " << i << " " << j << " " << k << " channel " << c;
          } else {
            EXPECT_LT(v, 0) << "below the horizon, bin " << i << " " << j << " " << k << " channel "
                            << c;
          }
        }
        (in[2] > 0 && out[2] > 0 ? above : below) += 1;
      }
  EXPECT_GT(above, 1000);
  EXPECT_GT(below, 100);
  std::filesystem::remove(path);
}

}  // namespace
