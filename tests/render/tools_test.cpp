// tools: EXR and PNG written through OpenEXR and libpng, read back through the OpenImageIO
// module (loaded at the first read); figures drawn by concurrent gnuplot processes, all or none.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "brdfkit/tools/image_io.hpp"
#include "brdfkit/tools/plot.hpp"
#include "temp.hpp"

namespace {

using namespace brdfkit;
namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = test_support::temp_path(name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> n;
  for (const auto& e : fs::directory_iterator(dir)) n.push_back(e.path().filename().string());
  return n;
}

TEST(ImageFiles, AnExrReadsBackBitForBit) {
  const fs::path dir = fresh_dir("tools_exr");
  // 7 x 3, every value different: tiny, huge, zero, and a fraction float cannot round
  render::Image img(7, 3, 3);
  for (std::size_t i = 0; i < img.data.size(); ++i)
    img.data[i] = std::ldexp(1.0f + static_cast<float>(i) / 64, static_cast<int>(i % 11) * 9 - 50);
  img.data[4] = 0;
  tools::write_exr(dir / "a.exr", img);
  const render::Image back = tools::read_image(dir / "a.exr");
  ASSERT_EQ(back.width, 7);
  ASSERT_EQ(back.height, 3);
  ASSERT_EQ(back.channels, 3);
  EXPECT_EQ(back.data, img.data);  // R, G, B in their places (OpenEXR stores them sorted B, G, R)
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"a.exr"});  // no temporary left
}

TEST(ImageFiles, APngReadsBackAsItsSrgbDecoding) {
  const fs::path dir = fresh_dir("tools_png");
  const int w = 5, h = 4;
  std::vector<unsigned char> rgb(static_cast<std::size_t>(w * h * 3));
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<unsigned char>((i * 37) % 256);
  tools::write_png(dir / "a.png", w, h, rgb);
  std::ifstream f(dir / "a.png", std::ios::binary);
  const std::string head((std::istreambuf_iterator<char>(f)), {});
  ASSERT_GE(head.size(), 8u);
  EXPECT_EQ(head.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const render::Image back = tools::read_image(dir / "a.png");
  ASSERT_EQ(back.width, w);
  ASSERT_EQ(back.height, h);
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    const double v = rgb[i] / 255.0;  // IEC 61966-2-1 decoding, written out here
    const double lin = v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
    ASSERT_NEAR(back.data[i], lin, 1e-6) << "byte " << i;
  }
}

TEST(ImageFiles, AWrongPixelCountIsRefusedAndWritesNothing) {
  const fs::path dir = fresh_dir("tools_bad");
  EXPECT_THROW(tools::write_exr(dir / "a.exr", 4, 4, {"R", "G", "B"}, std::vector<float>(47)),
               std::invalid_argument);
  EXPECT_THROW(tools::write_png(dir / "a.png", 4, 4, std::vector<unsigned char>(47)),
               std::invalid_argument);
  EXPECT_TRUE(names_in(dir).empty());
}

std::vector<tools::PlotPanel> line_panel(const std::string& extra) {
  tools::PlotSeries s{"y = x^2", "lines", "1:2", {}};
  for (int i = 0; i <= 10; ++i) s.rows.push_back({i * 0.1, i * i * 0.01});
  return {{"a figure", "x", "y", extra, {s}, false}};
}

TEST(Figures, SeveralAreDrawnAtOnce) {
  if (!tools::have_gnuplot()) GTEST_SKIP() << "no gnuplot";
  const fs::path dir = fresh_dir("tools_plots");
  tools::write_plots({{line_panel(""), dir / "a.png", 300, 200},
                      {line_panel("set logscale y"), dir / "b.png", 320, 240}});
  for (const char* n : {"a.png", "b.png"}) {
    const render::Image img = tools::read_image(dir / n);
    EXPECT_EQ(img.width, n[0] == 'a' ? 300 : 320) << n;
    EXPECT_EQ(img.height, n[0] == 'a' ? 200 : 240) << n;
  }
  EXPECT_EQ(names_in(dir).size(), 2u);
}

TEST(Figures, OneFailedFigureWritesNone) {
  if (!tools::have_gnuplot()) GTEST_SKIP() << "no gnuplot";
  const fs::path dir = fresh_dir("tools_plots_fail");
  std::string what;
  try {
    tools::write_plots({{line_panel(""), dir / "good.png", 300, 200},
                        {line_panel("set no_such_gnuplot_option"), dir / "bad.png", 300, 200}});
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  EXPECT_NE(what.find("bad.png: gnuplot failed"), std::string::npos) << what;
  EXPECT_TRUE(names_in(dir).empty());  // neither figure, no temporary
}

}  // namespace
