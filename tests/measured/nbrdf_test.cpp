// The Neural-BRDF reader against an independent evaluation: the weights read here with the raw
// HDF5 API, the network run in float as the repository's Mitsuba plugin runs it (nn.h), its
// input built from Rusinkiewicz angles as the training script builds it (coords.py,
// rangles_to_rvectors), and the direction pair made from the same angles as coords.py's
// hd_to_io makes it. brdfkit's reader builds the input from the pair instead, so the comparison
// also tests the io -> (h, d) conversion.
#include "brdfkit/measured/nbrdf.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <hwy/targets.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "brdfkit/core/error.hpp"
#include "test_paths.hpp"

namespace {

using namespace brdfkit;
using measured::read_nbrdf;

const std::string kNet = std::string(BRDFKIT_DATA_DIR) + "/nbrdf/aluminium.h5";
const std::string kPaint = std::string(BRDFKIT_DATA_DIR) + "/nbrdf/dark-red-paint.h5";

std::vector<float> raw_dataset(const std::string& file, const char* name) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
  const hid_t s = H5Dget_space(d);
  std::vector<float> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(s)));
  H5Dread(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(s);
  H5Dclose(d);
  H5Fclose(f);
  return v;
}

// nn.h's forward pass, in float
struct Reference {
  std::vector<float> w1, b1, w2, b2, w3, b3;
  explicit Reference(const std::string& file)
      : w1(raw_dataset(file, "dense_1/dense_1/kernel:0")),
        b1(raw_dataset(file, "dense_1/dense_1/bias:0")),
        w2(raw_dataset(file, "dense_2/dense_2/kernel:0")),
        b2(raw_dataset(file, "dense_2/dense_2/bias:0")),
        w3(raw_dataset(file, "dense_3/dense_3/kernel:0")),
        b3(raw_dataset(file, "dense_3/dense_3/bias:0")) {}
  std::vector<float> forward(const float x[6]) const {
    float a1[21] = {}, a2[21] = {};
    std::vector<float> a3(3, 0.0f);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 21; ++j) a1[j] += x[i] * w1[i * 21 + j];
    for (int i = 0; i < 21; ++i) a1[i] = std::max(a1[i] + b1[i], 0.0f);
    for (int i = 0; i < 21; ++i)
      for (int j = 0; j < 21; ++j) a2[j] += a1[i] * w2[i * 21 + j];
    for (int i = 0; i < 21; ++i) a2[i] = std::max(a2[i] + b2[i], 0.0f);
    for (int i = 0; i < 21; ++i)
      for (int j = 0; j < 3; ++j) a3[j] += a2[i] * w3[i * 3 + j];
    for (int j = 0; j < 3; ++j) a3[j] = std::max(std::exp(a3[j] + b3[j]) - 1.0f, 0.0f);
    return a3;
  }
  // the training script's input for (theta_h, theta_d, phi_d), phi_h = 0
  std::vector<float> at(double th, double td, double pd) const {
    const float x[6] = {float(std::sin(th)),
                        0.0f,
                        float(std::cos(th)),
                        float(std::sin(td) * std::cos(pd)),
                        float(std::sin(td) * std::sin(pd)),
                        float(std::cos(td))};
    return forward(x);
  }
};

// coords.py's hd_to_io: d rotated by theta_h about y, then by phi_h about z, is wi; wo is wi
// reflected about h
void pair_from_angles(double th, double ph, double td, double pd, Vec3<double>& wi,
                      Vec3<double>& wo) {
  const Vec3<double> d(std::sin(td) * std::cos(pd), std::sin(td) * std::sin(pd), std::cos(td));
  const Vec3<double> t(std::cos(th) * d.x + std::sin(th) * d.z, d.y,
                       -std::sin(th) * d.x + std::cos(th) * d.z);
  wi = {std::cos(ph) * t.x - std::sin(ph) * t.y, std::sin(ph) * t.x + std::cos(ph) * t.y, t.z};
  const Vec3<double> h(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  const double c = wi.x * h.x + wi.y * h.y + wi.z * h.z;
  wo = {2 * c * h.x - wi.x, 2 * c * h.y - wi.y, 2 * c * h.z - wi.z};
}

TEST(NeuralBrdf, MatchesAnIndependentEvaluationOfTheNetwork) {
  for (const std::string& file : {kNet, kPaint}) {
    const measured::NeuralBrdf net = read_nbrdf(file);
    const Reference ref(file);
    int compared = 0, asymmetric = 0;
    for (double th = 0.02; th < 1.5; th += 0.13)
      for (double td = 0.03; td < 1.5; td += 0.11)
        for (double pd = 0.1; pd < 6.28; pd += 0.7)
          for (double ph : {0.0, 1.1, 4.0}) {
            Vec3<double> wi, wo;
            pair_from_angles(th, ph, td, pd, wi, wo);
            if (!(wi.z > 1e-3 && wo.z > 1e-3)) continue;
            const std::vector<float> r = ref.at(th, td, pd);
            const Rgb<double> got = net.eval(wi, wo);
            for (int c = 0; c < 3; ++c)
              // float evaluation against double: 1e-5 relative plus float's absolute rounding
              ASSERT_NEAR(got[c], r[c], 1e-5 * r[c] + 1e-6)
                  << file << " theta_h " << th << " theta_d " << td << " phi_d " << pd << " phi_h "
                  << ph << " channel " << c;
            ++compared;
            // power: with wi and wo swapped (a reader taking wo for the light), the network
            // differs by more than the tolerance on most pairs (it is not reciprocal)
            const Rgb<double> swapped = net.eval(wo, wi);
            asymmetric += std::abs(swapped.x - r[0]) > 10 * (1e-5 * r[0] + 1e-6);
          }
    EXPECT_GT(compared, 3000);
    EXPECT_GT(asymmetric, compared / 2) << file;
    std::cout << file << ": " << compared << " pairs agree; a swapped reader would fail on "
              << asymmetric << "\n";
  }
}

TEST(NeuralBrdf, InputIsTheTrainingScriptsRusinkiewiczVectors) {
  for (double th : {0.0, 0.3, 1.2})
    for (double td : {0.0, 0.4, 1.3})
      for (double pd : {0.0, 1.0, 3.0, 5.5}) {
        Vec3<double> wi, wo;
        // at theta_h = 0, phi_h is undefined and taken as 0 (atan2(0, 0), as coords.py does)
        pair_from_angles(th, th > 0 ? 2.3 : 0.0, td, pd, wi, wo);
        const auto x = measured::nbrdf_input(wi, wo);
        const double want[6] = {
            std::sin(th), 0, std::cos(th), std::sin(td) * std::cos(pd), std::sin(td) * std::sin(pd),
            std::cos(td)};
        for (int k = 0; k < 6; ++k)
          EXPECT_NEAR(x[k], want[k], 1e-12) << th << " " << td << " " << pd << " component " << k;
      }
}

// nbrdf_forward runs its units innermost, compiled per Highway target (AVX2, which has FMA, SSE4
// and EMU128: each that the CPU has is run here); each sum must still be added in its inputs'
// order, without contraction, so it equals the textbook loops (written here, compiled for the
// baseline) to the bit, on 20,000 random inputs of both networks. Mutant rejected: the file
// compiled without -ffp-contract=off.
TEST(NeuralBrdf, ForwardPassIsThePlainLoopsToTheBit) {
  // every Highway target this CPU has and nbrdf_forward.cpp compiles (it leaves out SSSE3, AVX3
  // and AVX3_DL, whose dispatch slots are empty)
  for (const std::int64_t target : hwy::SupportedAndGeneratedTargets()) {
    if (target & (HWY_SSSE3 | HWY_AVX3 | HWY_AVX3_DL)) continue;
    hwy::SetSupportedTargetsForTest(target);
    SCOPED_TRACE(hwy::TargetName(target));
    for (const std::string& file : {kNet, kPaint}) {
      const measured::NbrdfWeights w = read_nbrdf(file).weights();
      std::mt19937_64 rng(7);
      std::uniform_real_distribution<double> u(-1, 1);
      for (int n = 0; n < 20000; ++n) {
        std::array<double, 6> x;
        for (double& v : x) v = u(rng);
        double a1[21], a2[21], want[3];
        for (int j = 0; j < 21; ++j) {
          double s = w.b1[j];
          for (int i = 0; i < 6; ++i) s += x[i] * w.w1[i * 21 + j];
          a1[j] = std::max(s, 0.0);
        }
        for (int j = 0; j < 21; ++j) {
          double s = w.b2[j];
          for (int i = 0; i < 21; ++i) s += a1[i] * w.w2[i * 21 + j];
          a2[j] = std::max(s, 0.0);
        }
        for (int j = 0; j < 3; ++j) {
          double s = w.b3[j];
          for (int i = 0; i < 21; ++i) s += a2[i] * w.w3[i * 3 + j];
          want[j] = std::max(std::expm1(s), 0.0);
        }
        const Rgb<double> got = measured::nbrdf_forward(w, x);
        for (int c = 0; c < 3; ++c) ASSERT_EQ(got[c], want[c]) << file << " input " << n;
      }
    }
  }
  hwy::SetSupportedTargetsForTest(0);
}

TEST(NeuralBrdf, ZeroAtAndBelowTheHorizon) {
  const measured::NeuralBrdf net = read_nbrdf(kNet);
  EXPECT_EQ(net.eval({0.6, 0, 0.8}, {0, 0.6, -0.8}).x, 0.0);
  EXPECT_EQ(net.eval({1, 0, 0}, {0, 0, 1}).y, 0.0);
  EXPECT_GT(net.eval({0, 0, 1}, {0, 0, 1}).x, 0.0);
}

std::string message_of(const std::string& file) {
  try {
    read_nbrdf(file);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(NeuralBrdf, BadFilesAreRejectedByName) {
  const auto dir = std::filesystem::temp_directory_path() / "brdfkit_nbrdf_test";
  std::filesystem::create_directories(dir);
  // not HDF5
  const std::string text = (dir / "text.h5").string();
  std::ofstream(text) << "not a network\n";
  EXPECT_NE(message_of(text).find("not an HDF5 file"), std::string::npos) << message_of(text);
  // truncated: the first 4 KiB of a real network
  const std::string cut = (dir / "cut.h5").string();
  {
    std::ifstream in(kNet, std::ios::binary);
    std::vector<char> head(4096);
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    std::ofstream(cut, std::ios::binary).write(head.data(), in.gcount());
  }
  const std::string m = message_of(cut);
  EXPECT_NE(m.find(cut), std::string::npos) << m;
  EXPECT_EQ(m.find("(no error)"), std::string::npos);
  // a first kernel of the wrong shape
  const std::string wrong = (dir / "wrong.h5").string();
  {
    const hid_t f = H5Fcreate(wrong.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hid_t g1 = H5Gcreate2(f, "dense_1", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const hid_t g2 = H5Gcreate2(g1, "dense_1", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t dims[2] = {5, 21};
    const hid_t sp = H5Screate_simple(2, dims, nullptr);
    const hid_t d =
        H5Dcreate2(g2, "kernel:0", H5T_IEEE_F32LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    std::vector<float> zeros(5 * 21, 0.0f);
    H5Dwrite(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros.data());
    H5Dclose(d);
    H5Sclose(sp);
    H5Gclose(g2);
    H5Gclose(g1);
    H5Fclose(f);
  }
  const std::string w = message_of(wrong);
  EXPECT_NE(w.find("dataset \"dense_1/dense_1/kernel:0\""), std::string::npos) << w;
  EXPECT_NE(w.find("expected shape [6, 21], found [5, 21]"), std::string::npos) << w;
  // a real network whose sidecar architecture disagrees
  const std::string net = (dir / "net.h5").string();
  std::filesystem::copy_file(kNet, net, std::filesystem::copy_options::overwrite_existing);
  std::ofstream(dir / "net.json") << R"({"config": {"layers": [{"class_name": "Dense",
      "config": {"units": 32, "activation": "relu", "use_bias": true}}, {}, {}, {}]}})";
  const std::string a = message_of(net);
  EXPECT_NE(a.find("key \"config.layers[0].config.units\": expected the integer 21, found the "
                   "number 32"),
            std::string::npos)
      << a;
  std::filesystem::remove(dir / "net.json");
  EXPECT_EQ(message_of(net), "(no error)");  // without the sidecar the weights are enough
  std::filesystem::remove_all(dir);
}

// A real network with one weight made NaN, or one bias made +inf: an error naming the dataset and
// the weight, never a network that evaluates to NaN (issue 32, item 5: a reader that dropped the
// finiteness check passed every gtest).
TEST(NeuralBrdf, NonFiniteWeightsAreRejectedByName) {
  const auto dir = std::filesystem::temp_directory_path() / "brdfkit_nbrdf_nonfinite";
  std::filesystem::create_directories(dir);
  struct Case {
    const char* dataset;
    std::size_t index;
    float value;
  };
  for (const Case c : {Case{"dense_1/dense_1/kernel:0", 17, std::nanf("")},
                       Case{"dense_3/dense_3/bias:0", 2, INFINITY}}) {
    const std::string net = (dir / "net.h5").string();
    std::filesystem::copy_file(kNet, net, std::filesystem::copy_options::overwrite_existing);
    {
      const hid_t f = H5Fopen(net.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
      ASSERT_GE(f, 0);
      const hid_t d = H5Dopen2(f, c.dataset, H5P_DEFAULT);
      ASSERT_GE(d, 0) << c.dataset;
      const hid_t sp = H5Dget_space(d);
      std::vector<float> w(static_cast<std::size_t>(H5Sget_simple_extent_npoints(sp)));
      ASSERT_GE(H5Dread(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, w.data()), 0);
      ASSERT_LT(c.index, w.size());
      w[c.index] = c.value;
      ASSERT_GE(H5Dwrite(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, w.data()), 0);
      H5Sclose(sp);
      H5Dclose(d);
      H5Fclose(f);
    }
    const std::string m = message_of(net);
    EXPECT_NE(m.find(std::string("dataset \"") + c.dataset + "\""), std::string::npos) << m;
    EXPECT_NE(m.find("weight " + std::to_string(c.index) + " is not finite"), std::string::npos)
        << m;
  }
  std::filesystem::remove_all(dir);
}

// Damaged networks the fuzz target (fuzz/fuzz_nbrdf.cpp) found: one makes libhdf5 request
// 0xec00000000000128 bytes, the other makes H5Dread itself fault (a segmentation fault in
// libhdf5's memcpy, which ended `brdfkit check` with signal 11 before the read was moved to a
// child process). Both are InputErrors naming the file; the fault is reported as libhdf5's.
TEST(NeuralBrdf, LibHdf5FaultsOnDamagedFilesAreInputErrors) {
  const std::string dir = std::string(BRDFKIT_TEST_FILES) + "/fuzz/nbrdf/";
  const std::string huge = message_of(dir + "huge_allocation.h5");
  EXPECT_NE(huge.find(dir + "huge_allocation.h5: "), std::string::npos) << huge;
  EXPECT_EQ(huge.find("(no error)"), std::string::npos);
  const std::string fault = message_of(dir + "h5dread_segfault.h5");
  EXPECT_EQ(fault, dir + "h5dread_segfault.h5: libhdf5 failed on it (killed by signal " +
                       std::to_string(SIGSEGV) + "): a damaged HDF5 file");
  // the reader still reads after a child's fault
  EXPECT_EQ(message_of(kNet), "(no error)");
}

}  // namespace
