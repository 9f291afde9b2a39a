// Scene JSON: every built-in scene loads; bad input names the file and the key; OBJ meshes and
// EXR environments are read.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "brdfkit/core/error.hpp"
#include "brdfkit/render/mesh.hpp"
#include "brdfkit/render/scene.hpp"
#include "brdfkit/render/shading.hpp"
#include "brdfkit/tools/image_io.hpp"
#include "temp.hpp"
#include "test_paths.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::render;
using json = nlohmann::json;

json minimal() {
  return json::parse(R"({
    "camera": {"position": [0, 1, 4], "target": [0, 0, 0], "width": 64, "height": 48},
    "materials": {"white": "materials/lambert_white.json"},
    "objects": [{"type": "sphere", "radius": 1, "material": "white"}],
    "lights": [{"type": "point", "position": [2, 3, 2], "intensity": 10}]
  })");
}

std::string error_of(const json& j) {
  try {
    parse_scene(j, "scene.json", tools::read_image);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SceneJson, BuiltInScenesLoad) {
  for (const auto& n : builtin_scene_names()) {
    const Scene s = builtin_scene(n);
    EXPECT_FALSE(s.objects.empty()) << n;
    EXPECT_FALSE(builtin_scene_description(n).empty());
    for (const auto& o : s.objects) EXPECT_TRUE(s.materials.count(o.material)) << n;
  }
  EXPECT_THROW(builtin_scene("nonexistent"), std::invalid_argument);
}

// material_grid's description names its spheres row by row as the camera sees them (issue 33,
// item 9: the grid had no labels): each named key is a sphere of that row, left to right on
// screen (the camera looks down -z from +z, so x grows to the right, and the back row is at
// the smaller z)
TEST(SceneJson, MaterialGridDescriptionNamesTheSpheresWhereTheyStand) {
  const Scene s = builtin_scene("material_grid");
  const std::string d = builtin_scene_description("material_grid");
  ASSERT_LT(s.camera.target.z, s.camera.position.z);
  int named = 0;
  for (const char* row : {"back row, left to right: ", "front row: "}) {
    const std::size_t at = d.find(row);
    ASSERT_NE(at, std::string::npos) << row;
    std::string list = d.substr(at + std::string(row).size());
    list = list.substr(0, list.find(';'));
    double last_x = -1e9, row_z = 0;
    bool first = true;
    for (std::size_t p = 0; p <= list.size();) {
      const std::size_t e = std::min(list.find(", ", p), list.size());
      const std::string key = list.substr(p, e - p);
      const auto o = std::find_if(s.objects.begin(), s.objects.end(),
                                  [&](const Object& x) { return x.material == key; });
      ASSERT_NE(o, s.objects.end()) << key;
      EXPECT_GT(o->center.x, last_x) << key << " is not right of the one before it";
      if (!first) {
        EXPECT_EQ(o->center.z, row_z) << key << " is not in its row";
      }
      last_x = o->center.x, row_z = o->center.z, first = false, ++named;
      p = e + 2;
    }
    if (std::string(row) == "front row: ") {
      EXPECT_GT(row_z, s.objects.front().center.z) << "the front row is not nearer the camera";
    }
  }
  EXPECT_EQ(named, 8);
}

TEST(SceneJson, MinimalSceneParses) {
  const Scene s = parse_scene(minimal(), "scene.json", tools::read_image);
  EXPECT_EQ(s.camera.width, 64);
  EXPECT_EQ(s.materials.at("white").name, "white_diffuse");
  EXPECT_EQ(s.lights.size(), 1u);
  EXPECT_EQ(s.shadow.pcf, 3);
}

TEST(SceneJson, BadInputNamesTheKey) {
  json j = minimal();
  j["objects"][0]["radius"] = -1;
  EXPECT_NE(error_of(j).find(
                "scene.json: key \"objects[0].radius\": expected a number in (0, 1e6], found -1"),
            std::string::npos)
      << error_of(j);
  j = minimal();
  j["objects"][0]["material"] = "gold";
  EXPECT_NE(error_of(j).find("key \"objects[0].material\": no material named \"gold\""),
            std::string::npos)
      << error_of(j);
  j = minimal();
  j["lights"][0]["colour"] = 1;
  EXPECT_NE(error_of(j).find("key \"lights[0].colour\": unknown key"), std::string::npos)
      << error_of(j);
  j = minimal();
  j["shadow_map"] = {{"pcf", 4}};
  EXPECT_NE(error_of(j).find("key \"shadow_map.pcf\": expected an odd kernel size"),
            std::string::npos)
      << error_of(j);
  j = minimal();
  j["camera"]["up"] = {0, 0, 0};
  EXPECT_NE(error_of(j).find("key \"camera.up\": expected a direction"), std::string::npos)
      << error_of(j);
  j = minimal();
  j["materials"]["white"] = "materials/nonexistent.json";
  EXPECT_NE(error_of(j).find("scene.json: key \"materials.white\": "), std::string::npos)
      << error_of(j);
  EXPECT_NE(error_of(j).find("no such file: materials/nonexistent.json"), std::string::npos)
      << error_of(j);
  j = minimal();
  j["materials"]["white"] = json::parse(R"({"name": "w", "model": "lambert", "kd": -0.5})");
  EXPECT_NE(error_of(j).find("(materials.white): key \"kd\": expected a number"), std::string::npos)
      << error_of(j);
  j = minimal();
  j["materials"]["a-b"] = "materials/lambert_white.json";
  EXPECT_NE(error_of(j).find("key \"materials.a-b\": material names may use only letters"),
            std::string::npos)
      << error_of(j);
  j = minimal();
  j["lights"][0]["position"] = {1e300, 0, 0};
  EXPECT_NE(error_of(j).find("key \"lights[0].position[0]\": expected a number in [-1e6, 1e6]"),
            std::string::npos)
      << error_of(j);
  j = minimal();
  j["lights"][0] = {{"type", "directional"}, {"direction", {1e-200, 0, 0}}, {"irradiance", 1}};
  EXPECT_NE(error_of(j).find("key \"lights[0].direction\": expected a direction"),
            std::string::npos)
      << error_of(j);
  j = minimal();
  j["camera"]["fov_y"] = 1e-300;
  EXPECT_NE(error_of(j).find("key \"camera.fov_y\""), std::string::npos) << error_of(j);
  j = minimal();
  j["lights"] = json::array();
  for (int i = 0; i < 13; ++i) j["lights"].push_back(minimal()["lights"][0]);
  EXPECT_NE(error_of(j).find("key \"lights\": at most 12 lights"), std::string::npos)
      << error_of(j);
  j = minimal();
  j["lights"] = json::array();
  EXPECT_NE(error_of(j).find("neither lights nor an environment"), std::string::npos)
      << error_of(j);
  j = minimal();
  j["environment"] = {{"file", "nonexistent.exr"}};
  EXPECT_NE(error_of(j).find("nonexistent.exr"), std::string::npos) << error_of(j);
}

TEST(SceneJson, ObjMeshWithComputedNormals) {
  Object o;
  o.type = Object::Type::mesh;
  o.file = std::filesystem::path(BRDFKIT_TEST_FILES) / "tetrahedron.obj";
  o.scale = 2;
  const Mesh m = tessellate(o);
  EXPECT_EQ(m.index.size(), 12u);
  // the apex normal is the area-weighted mean of its three faces: it points up
  EXPECT_GT(m.normal[1], 0.5);
  for (std::size_t i = 0; i < m.vertices(); ++i) {
    const Vec3<double> n(m.normal[3 * i], m.normal[3 * i + 1], m.normal[3 * i + 2]);
    const Vec3<double> t(m.tangent[3 * i], m.tangent[3 * i + 1], m.tangent[3 * i + 2]);
    EXPECT_NEAR(glm::length(n), 1, 1e-6);
    EXPECT_NEAR(glm::dot(n, t), 0, 1e-6);
  }
  o.file = "nonexistent.obj";
  EXPECT_THROW(tessellate(o), core::InputError);
}

// tessellate(an OBJ of `text`) throws InputError whose message contains `needle`.
void expect_obj_refused(const std::string& name, const std::string& text,
                        const std::string& needle) {
  Object o;
  o.type = Object::Type::mesh;
  o.file = test_support::temp_path(name);
  std::ofstream(o.file, std::ios::binary) << text;
  try {
    tessellate(o);
    ADD_FAILURE() << name << ": no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(SceneJson, ObjLinesEndWhereTinyobjloaderEndsThem) {
  // tinyobjloader ends a line at \n, \r or \r\n; a vw line after a lone \r (fuzz_obj found one,
  // with a joint id of 1e30 that tinyobjloader converted to int: UB) is refused on the line an
  // editor shows it on, and so are the checked values after one
  const std::string tri = "v 0 1 0\nv -0.8 -0.5 0.5\nv 0.8 -0.5 0.5\n";
  expect_obj_refused("cr_vw.obj", "# comment\rvw 2 1e30 1.0\n" + tri + "f 1 2 3\n",
                     "cr_vw.obj: line 2: vw (skin weight) lines are not supported");
  expect_obj_refused(
      "crlf_nan.obj", "v 0 1 0\r\nv nan 0 0\r\n",
      "crlf_nan.obj: line 2: v value 1: expected a finite decimal number (exponent within "
      "300), found \"nan\"");
  expect_obj_refused(
      "cr_nan.obj", "# a\rv 0 1 0\rv 0 inf 0\r",
      "cr_nan.obj: line 3: v value 2: expected a finite decimal number (exponent within "
      "300), found \"inf\"");
}

// Numbers as tinyobjloader's own parser reads them, not only as strtod does: fuzz_obj found
// "0e21474836480" (0 to strtod), whose exponent overflowed tinyobjloader's int (UB); "0e999" is 0
// to strtod and NaN to tinyobjloader (0 x 5^999); "0x10" is 16 to strtod and 0 to it. Refused;
// the forms both read alike are read. Mutant: without plain_decimal() the first three pass
// (and tessellate's own finiteness check then fails on the NaN, or the mesh renders).
TEST(SceneJson, ObjNumbersAreThoseTinyobjloaderReadsAsStrtodDoes) {
  const std::string tail = " 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  for (const std::string bad : {"0e21474836480", "0e999", "0x10", "1e0301", "1.5e", ".e5", "e5"})
    expect_obj_refused("bad_number.obj", "v " + bad + tail,
                       "bad_number.obj: line 1: v value 1: expected a finite decimal number "
                       "(exponent within 300), found \"" +
                           bad + "\"");
  Object o;
  o.type = Object::Type::mesh;
  o.file = test_support::temp_path("good_numbers.obj");
  std::ofstream(o.file, std::ios::binary)
      << "v 1e-300 +.5 -2.\nv 2.5E+02 0e300 1e005\nv 0 1 000e-0007\nf 1 2 3\n";
  const Mesh m = tessellate(o);
  ASSERT_EQ(m.position.size(), 9u);
  // a tag line's values go through the same parser, unchecked: t lines are ignored (made
  // comments), so one with the overflowing exponent renders the triangle, as a mesh without it
  // (where tinyobjloader read it, the sanitizer build, which the README's test command runs,
  // stops at the overflow)
  std::ofstream(o.file, std::ios::binary) << "v 0 0 0\nv 1 0 0\n \tt crease 0/1/0 0e21474836480\n"
                                          << "v 0 1 0\nf 1 2 3\n";
  EXPECT_EQ(tessellate(o).position.size(), 9u);
  EXPECT_EQ(m.position[1], 0.5f);
  EXPECT_EQ(m.position[2], -2.0f);
  EXPECT_EQ(m.position[3], 250.0f);
  EXPECT_EQ(m.position[4], 0.0f);
  EXPECT_EQ(m.position[5], 1e5f);
}

TEST(SceneJson, ExrEnvironmentRoundTrip) {
  const auto dir = brdfkit::test_support::temp_path("bk_scene_test");
  std::filesystem::create_directories(dir);
  tools::write_exr(dir / "sky.exr", procedural_sky(64));
  json j = minimal();
  j["environment"] = {{"file", (dir / "sky.exr").string()}, {"scale", 0.5}};
  const Scene s = parse_scene(j, dir / "scene.json", tools::read_image);
  ASSERT_TRUE(s.environment.has_value());
  EXPECT_EQ(s.environment->radiance.width, 64);
  EXPECT_EQ(s.environment->radiance.height, 32);
  EXPECT_FLOAT_EQ(s.environment->radiance.data[100], procedural_sky(64).data[100]);
  // a lat-long lookup at a texel centre returns the texel
  const Vec2<double> uv((5 + 0.5) / 64, (7 + 0.5) / 32);
  EXPECT_NEAR(sample_bilinear(s.environment->radiance, uv).x, s.environment->radiance.at(5, 7)[0],
              1e-6);
  // and latlong_uv inverts the sky's parameterisation
  const Vec3<double> d = glm::normalize(Vec3<double>(0.3, 0.5, -0.8));
  const Vec2<double> q = latlong_uv(d);
  const double theta = q.y * core::kPi, phi = (q.x - 0.5) * 2 * core::kPi;
  EXPECT_NEAR(std::sin(theta) * std::sin(phi), d.x, 1e-12);
  EXPECT_NEAR(-std::sin(theta) * std::cos(phi), d.z, 1e-12);
}

std::filesystem::path test_file(const std::string& name) {
  return std::filesystem::path(BRDFKIT_TEST_FILES) / name;
}

TEST(EnvironmentImage, TiledAndScanlineExrReadTheSame) {
  // the same 21 x 13 pattern, one file in 8 x 8 tiles with its data window at (3, 2)
  const Image tiled = tools::read_image(test_file("env_tiled.exr"));
  const Image lines = tools::read_image(test_file("env_scanline.exr"));
  ASSERT_EQ(tiled.width, 21);
  ASSERT_EQ(tiled.height, 13);
  EXPECT_EQ(tiled.data, lines.data);
  EXPECT_FLOAT_EQ(lines.at(20, 12)[0], 4.0f);  // the bottom-right corner of the fill
  EXPECT_FLOAT_EQ(lines.at(20, 0)[1], 0.5f);   // the top-right
}

// read_image(file) throws InputError whose message contains `needle`.
void expect_image_refused(const std::string& file, const std::string& needle) {
  try {
    tools::read_image(test_file(file));
    ADD_FAILURE() << file << ": no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

// The inputs fuzz_obj found (tests/data/fuzz/obj, also its seeds), as files: the overflowing
// exponent in a v line is refused, in a t line ignored (the sanitizer build would stop in
// tinyobjloader on either if it read them)
TEST(SceneJson, TheObjFilesFuzzingFoundAreReadSafely) {
  Object o;
  o.type = Object::Type::mesh;
  o.file = test_file("fuzz/obj/exponent_overflow.obj");
  try {
    tessellate(o);
    ADD_FAILURE() << "exponent_overflow.obj: no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("exponent_overflow.obj: line 2: v value 5: expected a "
                                         "finite decimal number (exponent within 300), found "
                                         "\"0e21474836480\""),
              std::string::npos)
        << e.what();
  }
  o.file = test_file("fuzz/obj/tag_exponent_overflow.obj");
  EXPECT_EQ(tessellate(o).position.size(), 9u);
}

TEST(EnvironmentImage, AVolumeImageIsRefusedFromItsHeader) {
  // a 2 x 2 x 8 DDS volume texture: reading it into a 2 x 2 buffer wrote 8 times past its end
  expect_image_refused("fuzz/image/volume.dds", "volume.dds: header: a volume image of depth 8");
}

TEST(EnvironmentImage, AFormatEnvironmentsDoNotUseIsRefusedBeforeItsReaderRuns) {
  // 183 bytes of DDS (found by fuzz_image in CI's 30 s) kept OpenImageIO's DDS reader busy for
  // over 90 s; only the formats an environment map comes in are read
  expect_image_refused("fuzz/image/hang.dds",
                       "hang.dds: header: a dds image; environment images are");
}

TEST(EnvironmentImage, AnExrAttributeLargerThanTheFileIsRefusedBeforeOpenExrReadsIt) {
  // one byte of a 703-byte EXR changed: "Software" claims 1.7 GB, which OpenEXR allocated (and
  // filled for 15 s) before finding the file short. Here and below the byte is the first of the
  // attribute's size field, counted from 1: "Software" starts the file's 153rd byte, its NUL and
  // "string" and its NUL take 16 (read off the file with a hex dump)
  expect_image_refused("fuzz/image/attribute_size.exr",
                       "attribute_size.exr: byte 169: EXR attribute "
                       "\"Software\" (string) claims 1677721737 bytes");
}

TEST(EnvironmentImage, AnExrHeaderThatCannotDescribeACompleteFileIsRefusedBeforeOpenExrReadsIt) {
  // OpenEXR 3.1 allocates what a header claims when it opens the file. 649 bytes whose one tile
  // covers a 16384 x 16384 window: OpenEXR accepted the 64 x 64 tile's data as the whole tile and
  // read_image returned the image after 8 GB and 31 s (22 s under AddressSanitizer in the open
  // alone, allocating tile buffers)
  expect_image_refused("fuzz/image/huge_window.exr",
                       "huge_window.exr: byte 363: an EXR data window of 16384 x 16384 with 3 "
                       "channels (805306368 values) in a file of 649 bytes; a complete file holds "
                       "at most 65536 values per byte");
  // the same tile over a 64 x 64 window
  expect_image_refused("fuzz/image/huge_tile.exr",
                       "huge_tile.exr: byte 561: an EXR tile of 16384 x 16384 with 3 channels "
                       "(805306368 values) in a file of 649 bytes");
  // 1 x 5000000 (few values) in as many uncompressed chunks: a 40 MB offset table from 574 bytes
  expect_image_refused("fuzz/image/many_chunks.exr",
                       "many_chunks.exr: byte 369: an EXR data window of 1 x 5000000 in 5000000 "
                       "chunks, whose offsets alone take 40000000 bytes, in a file of 574 bytes");
  // found by fuzz_image here: a channel list whose size field (55) is larger than its channels
  // (19 bytes). OpenEXR reads the channels, not the size, so it read the next attribute from
  // another place than a walk that skips 55 bytes, and allocated 980 MB for it
  expect_image_refused(
      "fuzz/image/channel_list.exr",
      "channel_list.exr: byte 51: EXR attribute \"Exif:Im2026:12}16 20:04:26channe\" "
      "(chlist) claims 55 bytes; the channel list ends after 19");
  // the same for a fixed-size type: OpenEXR reads compression's one byte whatever the size says
  expect_image_refused("fuzz/image/fixed_size.exr",
                       "fixed_size.exr: byte 341: EXR attribute \"compression\" (compression) "
                       "claims 2 bytes; its type has 1");
}

// The process may allocate at most `bytes` more than it has (Linux counts heap and private
// mappings against RLIMIT_DATA).
void limit_data(std::size_t bytes) {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages[6] = {};
  for (auto& p : pages) statm >> p;  // size resident shared text lib data
  const rlim_t now = static_cast<rlim_t>(pages[5] * static_cast<std::size_t>(::getpagesize()));
  const rlimit r{now + bytes, now + bytes};
  ::setrlimit(RLIMIT_DATA, &r);
}

// A binary PPM header claiming `side` x `side` RGB, padded with zero pixel bytes to `bytes`.
std::filesystem::path truncated_ppm(const std::string& name, int side, std::size_t bytes) {
  const std::string header = "P6\n" + std::to_string(side) + " " + std::to_string(side) + "\n255\n";
  const auto file = test_support::temp_path(name);
  std::ofstream(file, std::ios::binary)
      << header << std::string(bytes - std::min(bytes, header.size()), '\0');
  EXPECT_EQ(std::filesystem::file_size(file), bytes);
  return file;
}

std::string read_error(const std::filesystem::path& file) {
  try {
    tools::read_image(file);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(EnvironmentImage, AHeaderThatClaimsMoreValuesThanItsFileCanHoldIsRefusedBeforeDecoding) {
  // fuzz_image ran out of its 2 GB in CI on a PNG it made (the input stayed on the CI machine).
  // OpenImageIO 2.4 holds a whole PNG when it is interlaced: these 74 bytes, made here, claim
  // 16384 x 16384 x 4 at 16 bits and took 2.3 GB before libpng found the data missing.
  expect_image_refused("fuzz/image/interlaced_huge.png",
                       "interlaced_huge.png: header: the image is 16384 x 16384 with 4 channels "
                       "(1073741824 values) in a file of 74 bytes; a complete file holds at most "
                       "65536 values per byte");
  expect_image_refused("fuzz/image/huge_truncated.ppm", "huge_truncated.ppm: header: the image is");
  // fuzz_image, in the CI command: 322 bytes whose tEXt chunk claims 1.85 GB, which libpng
  // allocated when it read the chunk (2.1 GB in all under ASan, past the fuzzer's 2 GB). Every
  // chunk must fit in the file before libpng sees it.
  expect_image_refused("fuzz/image/chunk_too_long.png",
                       "chunk_too_long.png: byte 55: PNG chunk \"tEXt\" claims 1852075895 bytes of "
                       "data; the file holds 256 after its header");
  // the edges of the rule, exactly: 16384^2 x 3 = 805306368 values = 65536 x 12288 bytes, and
  // images of at most 2^24 values are read whatever their file's size (2364^2 x 3 <= 2^24 <
  // 2365^2 x 3); each one not refused fails where its pixels are missing
  static_assert(16384LL * 16384 * 3 == tools::kMaxValuesPerFileByte * 12288);
  static_assert(2364LL * 2364 * 3 <= tools::kImageValuesAlwaysRead &&
                2365LL * 2365 * 3 > tools::kImageValuesAlwaysRead);
  const std::string refused = ": header: the image is", unread = ": cannot read the pixels";
  EXPECT_NE(read_error(truncated_ppm("at.ppm", 16384, 12288)).find("at.ppm" + unread),
            std::string::npos);
  EXPECT_NE(read_error(truncated_ppm("below.ppm", 16384, 12287)).find("below.ppm" + refused),
            std::string::npos);
  EXPECT_NE(read_error(truncated_ppm("small.ppm", 2364, 22)).find("small.ppm" + unread),
            std::string::npos);
  EXPECT_NE(read_error(truncated_ppm("large.ppm", 2365, 22)).find("large.ppm" + refused),
            std::string::npos);
}

TEST(EnvironmentImage, TheMostCompressibleImagesBrdfkitWritesAreRead) {
  // a constant image compresses best: 4096 x 2048 RGB (25165824 values, above 2^24) as the
  // 8-bit PNG and the float EXR (ZIP) that brdfkit writes, each within the values-per-byte bound
  const int w = 4096, h = 2048;
  const double values = 3.0 * w * h;
  const auto png = test_support::temp_path("constant.png");
  tools::write_png(png, w, h, std::vector<unsigned char>(3 * std::size_t{w} * h, 128));
  const auto exr = test_support::temp_path("constant.exr");
  tools::write_exr(exr, w, h, {"R", "G", "B"}, std::vector<float>(3 * std::size_t{w} * h, 0.5f));
  for (const auto& file : {png, exr}) {
    const double per_byte = values / static_cast<double>(std::filesystem::file_size(file));
    std::printf("%s: %.0f values per byte\n", file.filename().c_str(), per_byte);
    EXPECT_LT(per_byte, static_cast<double>(tools::kMaxValuesPerFileByte)) << file;
    const Image img = tools::read_image(file);
    EXPECT_EQ(img.width, w);
    EXPECT_EQ(img.height, h);
  }
}

TEST(EnvironmentImage, AHeaderThatClaimsMorePixelsThanTheFileHoldsFailsBeforeAllocatingThem) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "the sanitizers' shadow memory counts against RLIMIT_DATA";
#endif
  // 12288 bytes claim 16384 x 16384 RGB, as many values as the header check lets a file of that
  // size claim: 3.2 GB of floats that were allocated before the pixels turned out to be missing
  // (std::bad_alloc where memory is limited, not core::InputError). The pixels are read a band
  // of rows at a time, so the read fails at the first band that is not there.
  const auto file = truncated_ppm("huge_truncated.ppm", 16384, 12288);
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        limit_data(std::size_t{1} << 30);
        try {
          tools::read_image(file);
        } catch (const core::InputError& e) {
          std::fprintf(stderr, "%s\n", e.what());
          std::exit(0);
        }
        std::exit(1);
      },
      ::testing::ExitedWithCode(0), "huge_truncated.ppm: cannot read the pixels");
}

TEST(Shading, IrradianceOfAUniformSkyIsItsRadiance) {
  // a constant environment L: E(n) / pi = L for every n (the cosine integral is pi)
  Image env(64, 32, 3);
  std::fill(env.data.begin(), env.data.end(), 0.7f);
  const Image irr = irradiance_map(env, 16, 8);
  for (float v : irr.data) EXPECT_NEAR(v, 0.7, 0.7 * 2e-3);
}

TEST(Shading, SpecularAlbedoTableIsBelowOneAndMatchesTheDielectricAtNormalIncidence) {
  const Material m =
      load_material(std::filesystem::path(BRDFKIT_DATA_DIR) / "materials" / "red_plastic.json");
  const auto t = specular_albedo_table(m);
  ASSERT_EQ(t.size(), static_cast<std::size_t>(kAlbedoTableSize));
  for (const auto& a : t) {
    EXPECT_LT(a.x, 1.0);
    EXPECT_GT(a.x, 0.0);
  }
  // ks * ~F(0) = 0.55 * 0.04 at normal incidence, a little less for masking
  EXPECT_NEAR(t.back().x, 0.55 * 0.04, 0.004);
  // rising toward grazing (Fresnel), as for every dielectric coat
  EXPECT_GT(t[3].x, t.back().x);
}

}  // namespace
