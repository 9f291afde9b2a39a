#include "brdfkit/measured/formats.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "brdfkit/core/error.hpp"
#include "brdfkit/measured/color.hpp"
#include "brdfkit/measured/gonio.hpp"
#include "mutants.hpp"
#include "temp.hpp"
#include "test_paths.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::measured;

std::filesystem::path tmp(const std::string& name) {
  return brdfkit::test_support::temp_path(name);
}
std::string data(const std::string& f) {
  return std::string(BRDFKIT_DATA_DIR) + "/measured/" + f;
}
// inputs the fuzz targets (fuzz/) found, kept as seeds of their corpora too
std::string found(const std::string& f) {
  return std::string(BRDFKIT_TEST_FILES) + "/fuzz/" + f;
}

void write_text(const std::filesystem::path& p, const std::string& s) {
  std::ofstream(p) << s;
}

template <class F>
void expect_error(F&& read, const std::string& needle) {
  try {
    read();
    ADD_FAILURE() << "no error, expected: " << needle;
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Astm, ReadsTheCornellMeasurements) {
  for (const char* f : {"acryl_blue.astm", "cayman.astm"}) {
    const Table t = read_astm(data(f));
    EXPECT_EQ(t.samples.size(), 1439u) << f;
    EXPECT_EQ(t.quantity, Quantity::brdf);
    EXPECT_EQ(t.channels, 3);
    std::set<long> incidences;
    for (const auto& s : t.samples) incidences.insert(std::lround(s.wi.z * 1e6));
    EXPECT_EQ(incidences.size(), 8u);  // theta_i 10 ... 80 deg
  }
}

TEST(Astm, FlatSpectrumIsWhite) {
  // a spectrally flat f = 1 must come out (1, 1, 1) in linear sRGB within 1% (D65, CIE 1931)
  std::string s = "MEAS_NAME BRDF\nNUM_POINTS 1\nVARS theta_i,phi_i,theta_s,phi_s";
  for (int l = 400; l <= 700; l += 10) s += "," + std::to_string(l) + "nm";
  s += "\n0.1,0,0.2,3.14";
  for (int l = 400; l <= 700; l += 10) s += ",1";
  write_text(tmp("flat.astm"), s + "\n");
  const Table t = read_astm(tmp("flat.astm"));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(t.samples[0].value[c], 1.0, 0.01) << c;
}

TEST(Astm, RejectsBadFilesNamingTheLine) {
  const auto p = tmp("bad.astm");
  write_text(p, "MEAS_NAME BRDF\nthis is not a header\n");
  expect_error([&] { read_astm(p); }, "line 2: expected a header line");
  write_text(p, "MEAS_NAME BRDF\n");
  expect_error([&] { read_astm(p); }, "no VARS line");
  write_text(p, "VARS theta_i,phi_i,theta_s,phi_s,R,G,B\n0.1,0,0.2,3.1,1,2,3\n0.1,0,0.2,3.1,1,2\n");
  expect_error([&] { read_astm(p); }, "line 3: expected 7 comma-separated values");
  write_text(p, "VARS theta_i,phi_i,theta_s,phi_s,R,G,B\n0.1,0,0.2,3.1,1,two,3\n");
  expect_error([&] { read_astm(p); }, "line 2: column \"G\": expected a number, found \"two\"");
  write_text(p, "VARS theta_i,phi_i,theta_s,phi_s,R,G,B\n0.1,0,0.2,3.1,1,nan,3\n");
  expect_error([&] { read_astm(p); }, "line 2: column \"G\": nan is not finite");
  write_text(p, "NUM_POINTS 3\nVARS theta_i,phi_i,theta_s,phi_s,R,G,B\n0.1,0,0.2,3.1,1,2,3\n");
  expect_error([&] { read_astm(p); }, "NUM_POINTS says 3, the file has 1 rows");
  write_text(p, "NUM_POINTS -4\nVARS theta_i,phi_i,theta_s,phi_s,R,G,B\n");
  expect_error([&] { read_astm(p); }, "line 1: NUM_POINTS: expected a count >= 0");
}

TEST(Astm, RejectsValuesWhoseConversionToSrgbOverflows) {
  // each value is finite, but D65 x ybar x 1e308 and 3.2406 x 1e308 are not: the sample was
  // Inf and NaN
  expect_error([] { read_astm(found("astm/spectral_overflow.astm")); },
               "spectral_overflow.astm: line 2: the values are too large to convert to linear "
               "sRGB from spectra");
  expect_error([] { read_astm(found("astm/xyz_overflow.astm")); },
               "xyz_overflow.astm: line 2: the values are too large to convert to linear sRGB "
               "from XYZ");
}

TEST(Csv, RoundTripsTheVirtualGonioreflectometer) {
  const AnalyticBrdf f(
      test_support::material(R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.3,
    "masking":"v_cavity","fresnel":{"type":"schlick","f0":0.04},"kd":0.3})"));
  GonioOptions o = parse_grid("random:500");
  o.missing = 0.1;
  const Table t = measure(f, o, "test");
  write_csv(t, tmp("rt.csv"));
  const Table back = read_csv(tmp("rt.csv"));
  ASSERT_EQ(back.samples.size(), t.samples.size());
  for (std::size_t i = 0; i < t.samples.size(); ++i) {
    EXPECT_EQ(back.samples[i].valid, t.samples[i].valid);
    if (t.samples[i].valid) {
      EXPECT_NEAR(back.samples[i].value.x, t.samples[i].value.x,
                  1e-9 * t.samples[i].value.x + 1e-15);
    }
    EXPECT_NEAR(back.samples[i].wo.z, t.samples[i].wo.z, 1e-9);
  }
}

TEST(Writers, ADescriptionWithANewlineStaysOnItsHeaderLine) {
  // a material name with a newline used to inject a header line into .astm and a row into .csv
  const AnalyticBrdf f(test_support::material(R"({"model":"lambert","kd":0.5})"));
  Table t = measure(f, parse_grid("random:20"), "test");
  t.description = "red\nNUM_POINTS 0\r\n1,2,3,4,5,6,7";
  write_astm(t, tmp("inject.astm"));
  EXPECT_EQ(read_astm(tmp("inject.astm")).samples.size(), t.samples.size());
  write_csv(t, tmp("inject.csv"));
  EXPECT_EQ(read_csv(tmp("inject.csv")).samples.size(), t.samples.size());
}

TEST(SolidAngleWeights, EachCellGoesToTheNearestMeasuredDirection) {
  // the reference is the direct O(cells x N) search the 3-d tree replaced
  const AnalyticBrdf f(test_support::material(R"({"model":"lambert","kd":0.5})"));
  Table t = measure(f, parse_grid("random:3000"), "test");
  // a few incidences of many samples, one with duplicated directions (ties go to the first)
  for (std::size_t i = 0; i < t.samples.size(); ++i)
    t.samples[i].wi = Vec3<double>(0, 0, 1) * (i % 3 == 0 ? 1.0 : 0.5);
  for (std::size_t i = 0; i < 200; i += 3) t.samples[i + 300].wo = t.samples[i].wo;
  assign_solid_angle_weights(t);
  auto dir = [](double th, double ph) {
    return Vec3<double>(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  };
  for (int group = 0; group < 2; ++group) {
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < t.samples.size(); ++i)
      if ((i % 3 == 0) == (group == 0)) idx.push_back(i);
    std::vector<double> w(idx.size(), 0);
    for (int a = 0; a < 90; ++a) {
      const double th0 = 0.5 * core::kPi * a / 90, th1 = 0.5 * core::kPi * (a + 1) / 90;
      const double cell = (std::cos(th0) - std::cos(th1)) * 2 * core::kPi / 360;
      for (int b = 0; b < 360; ++b) {
        const Vec3<double> d = dir(0.5 * (th0 + th1), 2 * core::kPi * (b + 0.5) / 360);
        std::size_t best = 0;
        double best_dot = -2;
        for (std::size_t k = 0; k < idx.size(); ++k) {
          const auto& o = t.samples[idx[k]].wo;
          const double dt = o.x * d.x + o.y * d.y + o.z * d.z;
          if (dt > best_dot) best_dot = dt, best = k;
        }
        w[best] += cell;
      }
    }
    for (std::size_t k = 0; k < idx.size(); ++k)
      EXPECT_NEAR(t.samples[idx[k]].weight, w[k], 1e-15) << k;
  }
}

// add_noise is measure()'s noise: log factors with mean -sigma^2/2 and standard deviation
// sigma (4e4 samples: the mean within 5 standard errors), one factor for the three channels of a
// sample, missing samples untouched, the same table for the same seed; sigma outside [0, 1] or
// NaN refused.
TEST(AddNoise, IsTheGonioreflectometersLogNormalNoise) {
  measured::Table t;
  for (int i = 0; i < 40000; ++i) {
    measured::Sample s;
    s.wi = s.wo = Vec3<double>(0, 0, 1);
    s.value = Rgb<double>(1, 2, 4);
    s.valid = i % 10 != 0;
    t.samples.push_back(s);
  }
  measured::Table a = t, b = t;
  measured::add_noise(a, 0.05, 9);
  measured::add_noise(b, 0.05, 9);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.samples.size(); ++i) {
    const Rgb<double> v = a.samples[i].value;
    EXPECT_EQ(v.x, b.samples[i].value.x);
    if (!t.samples[i].valid) {
      EXPECT_EQ(v.x, 1.0);
      continue;
    }
    EXPECT_NEAR(v.y / v.x, 2.0, 1e-12);
    EXPECT_NEAR(v.z / v.x, 4.0, 1e-12);
    const double l = std::log(v.x);
    sum += l, sum2 += l * l, ++n;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, -0.5 * 0.05 * 0.05, 5 * 0.05 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.05, 5 * 0.05 / std::sqrt(2.0 * n));
  measured::Table c = t;
  measured::add_noise(c, 0, 9);
  EXPECT_EQ(c.samples[1].value.x, 1.0);
  EXPECT_THROW(measured::add_noise(c, std::nan(""), 9), std::invalid_argument);
  EXPECT_THROW(measured::add_noise(c, 1.5, 9), std::invalid_argument);
}

// The CSV reader's cells go through std::from_chars where it reads what std::stod reads, and
// through stod otherwise (formats.cpp): the values are stod's to the bit, and a cell stod
// refuses is refused with the same message. The oracle is stod on the trimmed cell, whole.
TEST(Csv, CellsReadAsStodReadsThem) {
  std::mt19937_64 rng(37);
  std::vector<std::string> cells;
  char buf[64];
  for (int k = 0; k < 4000; ++k) {
    // finite doubles over the whole normal range, in the forms a file may hold them
    double v;
    do {
      const std::uint64_t bits = rng();
      std::memcpy(&v, &bits, sizeof v);
    } while (!std::isnormal(v));
    const char* forms[] = {"%.17g", "%.6e", "%.3f", "%a", "+%.9g", " %.12g\t", "%.0f", "%g"};
    const double x = k % 8 == 2 || k % 8 == 6 ? std::fmod(v, 1e6) : k % 8 == 4 ? std::fabs(v) : v;
    std::snprintf(buf, sizeof buf, forms[k % 8], x);
    cells.push_back(buf);
  }
  // (stod reads a hexadecimal subnormal, 0x1p-1074, and refuses a decimal one, 4.9e-324, as
  // out of range: from_chars is used for neither)
  for (const char* c : {"0", "-0", "0.0", ".5", "5.", "1e5", "1E-5", "0x1.8p3", "0x1p-1074",
                        "00012", "1e-307", "2.2250738585072014e-308", "1.7976931348623157e308"})
    cells.push_back(c);
  std::string text = "theta_i,phi_i,theta_o,phi_o,value\n";
  for (const auto& c : cells) text += "10,0,20,180," + c + "\n";
  const auto p = tmp("cells.csv");
  write_text(p, text);
  const Table t = read_csv(p);
  ASSERT_EQ(t.samples.size(), cells.size());
  for (std::size_t k = 0; k < cells.size(); ++k) {
    std::string c = cells[k];
    c.erase(0, c.find_first_not_of(" \t"));
    c.erase(c.find_last_not_of(" \t") + 1);
    EXPECT_EQ(t.samples[k].value.x, std::stod(c)) << cells[k];
  }
  // what stod refuses or reads as not finite: the same errors as before from_chars
  for (const auto& [cell, why] :
       std::vector<std::pair<std::string, std::string>>{{"1e400", "expected a number"},
                                                        {"-1e400", "expected a number"},
                                                        {"4.9e-324", "expected a number"},
                                                        {"1.5x", "expected a number"},
                                                        {"--1", "expected a number"},
                                                        {"1e", "expected a number"},
                                                        {"e5", "expected a number"},
                                                        {"inf", "inf is not finite"},
                                                        {"-infinity", "-infinity is not finite"},
                                                        {"nan", "nan is not finite"}}) {
    write_text(p, "10,0,20,180," + cell + "\n");
    expect_error([&] { read_csv(p); }, "line 1: column \"value\": " + why);
  }
}

TEST(Csv, RejectsBadFilesNamingTheLine) {
  const auto p = tmp("bad.csv");
  write_text(p, "theta_i,phi_i,theta_o,phi_o,r,g,b\n10,0,20,180,0.1,0.2\n");
  expect_error([&] { read_csv(p); }, "line 2: expected 7 values, found 6");
  write_text(p, "10,0,20,180,0.1\n10,0,twenty,180,0.1\n");
  expect_error([&] { read_csv(p); }, "line 2: column \"theta_o\": expected a number");
  write_text(p, "10,0,20,180,NaN\n");
  expect_error([&] { read_csv(p); }, "line 1: column \"value\": NaN is not finite");
  write_text(p, "10,0,2000,180,0.1\n");
  expect_error([&] { read_csv(p); }, "angle 2000 deg out of range");
  write_text(p, "# quantity: radiance\n10,0,20,180,0.1\n");
  expect_error([&] { read_csv(p); }, "line 1: quantity: expected brdf or brdf_cos");
  write_text(p, "# only comments\n");
  expect_error([&] { read_csv(p); }, "no data rows");
}

TEST(Alta, ReadsTheRetroReflectorsAndTheMerlSlice) {
  // the 3M file declares INV_STERADIAN_COSINE_FACTOR; the gray tape declares no output, which
  // the reader takes as INV_STERADIAN and says so in the description
  EXPECT_EQ(read_alta(data("retro-3M-jaune.dat")).quantity, Quantity::brdf_cos);
  const Table gray = read_alta(data("retro-gray-tape.dat"));
  EXPECT_EQ(gray.quantity, Quantity::brdf);
  EXPECT_NE(gray.description.find("no #PARAM_OUT"), std::string::npos);
  EXPECT_EQ(gray.channels, 1);
  EXPECT_GT(gray.samples.size(), 7000u);
  // the retro-reflection peak: wo = wi at theta 15 deg
  double best = 0;
  Vec3<double> at;
  for (const auto& s : gray.samples)
    if (std::abs(s.wi.z - std::cos(15 * M_PI / 180)) < 1e-9 && s.value.x > best)
      best = s.value.x, at = s.wo;
  EXPECT_NEAR(at.z, std::cos(15 * M_PI / 180), 1e-6);
  const Table felt = read_alta(data("pink-felt-1d.alta"));
  EXPECT_EQ(felt.samples.size(), 90u);
  EXPECT_EQ(felt.channels, 3);
  EXPECT_NEAR(felt.samples[0].value.x, 0.1097, 1e-3);
}

TEST(Alta, RejectsBadHeaders) {
  const auto p = tmp("bad.dat");
  write_text(p, "#DIM 3 1\n#PARAM_IN SOMETHING_ELSE\n");
  expect_error([&] { read_alta(p); }, "line 2: #PARAM_IN: supported are");
  write_text(p, "0.1 0.2 0.3 0.4\n");
  expect_error([&] { read_alta(p); }, "line 1: data before the #DIM");
  write_text(p, "#DIM 3 1\n#PARAM_IN ISOTROPIC_TL_TV_PROJ_DPHI\n0.1 0.2 0.3\n");
  expect_error([&] { read_alta(p); }, "line 3: expected 4 numbers");
}

TEST(Alta, RejectsAnglesBeyondATurn) {
  // theta_v = hypot(1.7e308, 1.7e308) was Inf, and wo = (NaN, NaN, NaN)
  expect_error([] { read_alta(found("alta/angle_overflow.alta")); },
               "angle_overflow.alta: line 3: column \"column 2\": angle 1.7e308 rad out of range");
}

TEST(Alta, RejectsHeaderLinesAfterTheData) {
  // a later #DIM 1 1 made the whole table grey (channels 1), RGB rows included
  expect_error([] { read_alta(found("alta/header_after_data.alta")); },
               "header_after_data.alta: line 5: #DIM after the first data row");
}

TEST(ReadTable, DispatchesOnTheExtension) {
  expect_error([] { read_table("x.unknown"); }, "unknown data format");
}

}  // namespace
