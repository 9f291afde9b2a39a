#include "brdfkit/measured/merl.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <thread>

#include <sys/stat.h>

#include "brdfkit/core/error.hpp"
#include "brdfkit/measured/gonio.hpp"
#include "mutants.hpp"
#include "temp.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::measured;

std::filesystem::path tmp(const std::string& name) {
  return brdfkit::test_support::temp_path(name);
}

TEST(MerlHalfDiff, RoundTripsRandomPairs) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 2000; ++i) {
    const double th = u(rng) * 1.5, td = u(rng) * 1.5, pd = (u(rng) * 2 - 1) * 3.1;
    Vec3<double> wi, wo;
    from_half_diff(th, td, pd, wi, wo);
    const HalfDiff hd = half_diff(wi, wo);
    EXPECT_NEAR(hd.theta_h, th, 1e-12);
    EXPECT_NEAR(hd.theta_d, td, 1e-12);
    EXPECT_NEAR(std::remainder(hd.phi_d - pd, 2 * M_PI), 0.0, 1e-9);
  }
}

TEST(MerlFile, ExactLayoutAndRoundTrip) {
  const AnalyticBrdf f(test_support::material(R"({"model":"lambert","kd":[0.3,0.5,0.7]})"));
  GonioOptions o;
  const Merl m = measure_merl(f, o);
  const auto path = tmp("lambert.binary");
  m.write(path);
  EXPECT_EQ(std::filesystem::file_size(path), kMerlFileBytes);
  std::ifstream in(path, std::ios::binary);
  std::int32_t dims[3];
  in.read(reinterpret_cast<char*>(dims), 12);
  EXPECT_EQ(dims[0], 90);
  EXPECT_EQ(dims[1], 90);
  EXPECT_EQ(dims[2], 180);
  // planar: channel c of bin i is at 12 + 8 (c N + i); stored = f / scale
  const std::size_t bin = Merl::index(10, 20, 30);
  for (int c = 0; c < 3; ++c) {
    in.seekg(static_cast<std::streamoff>(12 + 8 * (c * kMerlSize + bin)));
    double v;
    in.read(reinterpret_cast<char*>(&v), 8);
    EXPECT_NEAR(v * kMerlScale[c], f.material().params.kd[c] / M_PI, 1e-15);
  }
  const Merl back = Merl::read(path);
  EXPECT_EQ(back.valid_count(), m.valid_count());
  Rgb<double> a, b;
  ASSERT_TRUE(m.at(bin, a));
  ASSERT_TRUE(back.at(bin, b));
  EXPECT_EQ(a, b);
  std::filesystem::remove(path);
}

TEST(MerlLookup, BinCentresAndInterpolation) {
  const AnalyticBrdf f(
      test_support::material(R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.3,
    "masking":"smith_correlated","fresnel":{"type":"dielectric","eta":1.5},"kd":0.2})"));
  const Merl m = measure_merl(f, GonioOptions{});
  for (int i : {3, 40, 80})
    for (int j : {5, 30, 60})
      for (int k : {0, 45, 179}) {
        const HalfDiff c = Merl::bin_centre(i, j, k);
        Vec3<double> wi, wo;
        from_half_diff(c.theta_h, c.theta_d, c.phi_d, wi, wo);
        if (wi.z <= 0 || wo.z <= 0) continue;
        Rgb<double> near, interp;
        ASSERT_TRUE(m.lookup_nearest(wi, wo, near));
        ASSERT_TRUE(m.lookup_interpolated(wi, wo, interp));
        const Rgb<double> exact = f.eval(wi, wo);
        EXPECT_NEAR(near.x, exact.x, 1e-12 * exact.x);
        EXPECT_NEAR(interp.x, exact.x, 1e-9 * exact.x);
        // reciprocity of the lookup: the format folds phi_d
        Rgb<double> swapped;
        ASSERT_TRUE(m.lookup_interpolated(wo, wi, swapped));
        EXPECT_NEAR(swapped.x, interp.x, 1e-9 * interp.x);
      }
}

void write_bytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

void expect_input_error(const std::filesystem::path& p, const std::string& needle) {
  try {
    Merl::read(p);
    ADD_FAILURE() << "no error for " << p;
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
  }
}

// to_table() computes each angle's sine and cosine once: every one of the 1.46M samples must
// still be from_half_diff(bin_centre()) of its bin, with the measure of the bin, bit for bit
TEST(MerlTable, EverySampleIsItsBinCentreBitForBit) {
  Merl m;  // every bin missing but one: geometry and weight do not depend on the values
  m.set(Merl::index(3, 4, 5), Rgb<double>(0.25, 0.5, 0.75));
  const Table t = m.to_table("bins");
  ASSERT_EQ(t.samples.size(), kMerlSize);
  const double dtd = core::kPi / 2 / kMerlThetaD, dpd = core::kPi / kMerlPhiD;
  std::size_t off = 0, valid = 0, stale = 0;
  for (int i = 0; i < kMerlThetaH; ++i) {
    const double a = static_cast<double>(i) / kMerlThetaH,
                 b = static_cast<double>(i + 1) / kMerlThetaH;
    const double dth = (b * b - a * a) * core::kPi / 2;
    for (int j = 0; j < kMerlThetaD; ++j)
      for (int k = 0; k < kMerlPhiD; ++k) {
        const HalfDiff c = Merl::bin_centre(i, j, k);
        Vec3<double> wi, wo;
        from_half_diff(c.theta_h, c.theta_d, c.phi_d, wi, wo);
        const Sample& s = t.samples[Merl::index(i, j, k)];
        const double w = 4 * std::cos(c.theta_d) * std::sin(c.theta_d) * std::sin(c.theta_h) * dtd *
                         dpd * dth * 2 * core::kPi * 2;
        off += !(s.wi == wi && s.wo == wo && s.weight == w);
        valid += s.valid;
        if (!s.valid) stale += !(s.value == Rgb<double>(0));
      }
  }
  EXPECT_EQ(off, 0u) << "samples whose direction or weight differ from their bin's";
  EXPECT_EQ(stale, 0u) << "missing samples with a value other than 0";
  EXPECT_EQ(valid, 1u);
  EXPECT_TRUE(t.samples[Merl::index(3, 4, 5)].valid);
}

// A file that is not a regular one (a pipe) is read in sequence, to the same table
TEST(MerlFile, ReadsFromAPipe) {
  const auto good = tmp("pipe_source.binary");
  const Merl m = measure_merl(
      AnalyticBrdf(test_support::material(R"({"model":"lambert","kd":[0.1,0.5,0.9]})")),
      GonioOptions{});
  m.write(good);
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto fifo = tmp("merl.fifo");
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] {
    std::ofstream out(fifo, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  });
  const Merl r = Merl::read(fifo);
  writer.join();
  std::size_t differ = 0;
  for (std::size_t i = 0; i < kMerlSize; ++i) {
    Rgb<double> a(0), b(0);
    differ += m.at(i, a) != r.at(i, b) || a != b;
  }
  EXPECT_EQ(differ, 0u);
  std::filesystem::remove(fifo);
  std::filesystem::remove(good);
}

// A bin is missing when any channel is negative; at() then returns false and leaves f as it was
// (it wrote red before finding green missing). Mutant: the old loop fails the EXPECT_EQ.
TEST(MerlFile, ABinWithOneChannelMissingIsMissingAndWritesNothing) {
  const auto path = tmp("one_missing.binary");
  measure_merl(AnalyticBrdf(test_support::material(R"({"model":"lambert","kd":0.5})")),
               GonioOptions{})
      .write(path);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::size_t bin = Merl::index(10, 20, 30);
  const double missing = -1;
  std::memcpy(bytes.data() + 12 + 8 * (kMerlSize + bin), &missing, 8);  // green only
  write_bytes(path, bytes);
  const Merl m = Merl::read(path);
  const Rgb<double> before(7, 8, 9);
  Rgb<double> f = before;
  EXPECT_FALSE(m.at(bin, f));
  EXPECT_EQ(f, before);
  EXPECT_TRUE(m.at(bin + 1, f));  // its neighbour is read
  EXPECT_NEAR(f.x, 0.5 / M_PI, 1e-12);
  std::filesystem::remove(path);
}

TEST(MerlFile, RejectsBadFilesNamingTheOffset) {
  const auto good = tmp("good.binary");
  measure_merl(AnalyticBrdf(test_support::material(R"({"model":"lambert","kd":0.5})")),
               GonioOptions{})
      .write(good);
  std::string bytes;
  {
    std::ifstream in(good, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto bad = tmp("bad.binary");
  write_bytes(bad, bytes.substr(0, 1000));
  // byte offsets count from 1 (README's contract): 1000 bytes, the 1001st is missing
  expect_input_error(bad, "byte 1001: truncated");
  write_bytes(bad, bytes.substr(0, 7));
  expect_input_error(bad, "truncated header");
  std::string wrong = bytes;
  const std::int32_t d = -90;
  std::memcpy(wrong.data() + 4, &d, 4);
  write_bytes(bad, wrong);
  expect_input_error(bad, "byte 5: dimension theta_d: expected 90, found -90");
  std::string nan = bytes;
  const double q = std::nan("");
  std::memcpy(nan.data() + 12 + 8 * 12345, &q, 8);
  write_bytes(bad, nan);
  expect_input_error(bad, "byte " + std::to_string(12 + 8 * 12345 + 1) + ": non-finite value");
  // Merl::read checks the two halves of the data on two threads: one in the second half alone,
  // and with another later in the first half, the earliest is named
  const std::size_t late = 3 * kMerlSize - 7, mid = 3 * kMerlSize / 2 - 3;
  std::string inf = bytes;
  const double i = std::numeric_limits<double>::infinity();
  std::memcpy(inf.data() + 12 + 8 * late, &i, 8);
  write_bytes(bad, inf);
  expect_input_error(bad, "byte " + std::to_string(12 + 8 * late + 1) + ": non-finite value");
  std::memcpy(inf.data() + 12 + 8 * mid, &i, 8);
  write_bytes(bad, inf);
  expect_input_error(bad, "byte " + std::to_string(12 + 8 * mid + 1) + ": non-finite value");
  // truncated in the second half of the data (one of the two parallel reads comes back short:
  // read in sequence, as the size is wrong)
  write_bytes(bad, bytes.substr(0, bytes.size() - 80));
  expect_input_error(bad, "byte " + std::to_string(bytes.size() - 80 + 1) + ": truncated");
  write_bytes(bad, bytes + "x");
  expect_input_error(bad, "byte " + std::to_string(bytes.size() + 1) + ": trailing bytes");
  write_bytes(bad, "garbage, not a MERL file at all");
  expect_input_error(bad, "dimension theta_h");
  expect_input_error(tmp("nonexistent.binary"), "cannot open");
  std::filesystem::remove(good);
  std::filesystem::remove(bad);
}

}  // namespace
