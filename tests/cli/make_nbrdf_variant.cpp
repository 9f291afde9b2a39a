// make_nbrdf_variant IN.h5 OUT.h5 extra-layer | scale FACTOR
// Writes hostile variants of a Neural-BRDF network (Keras weights) for the CLI tests:
//   extra-layer: a copy with a fourth Dense layer (the group dense_3 copied as dense_4, and
//                "dense_4" added to the root's layer_names), which Keras would refuse to load
//                into the 6-21-21-3 model;
//   scale F:     a copy with the last layer's kernel multiplied by F (1e30 makes exp(y) - 1
//                overflow at some directions while every weight stays a finite float).
#include <hdf5.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace {
int fail(const char* what) {
  std::fprintf(stderr, "make_nbrdf_variant: %s\n", what);
  return 1;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) return fail("usage: make_nbrdf_variant IN.h5 OUT.h5 extra-layer | scale FACTOR");
  const std::string mode = argv[3];
  std::error_code ec;
  std::filesystem::copy_file(argv[1], argv[2], std::filesystem::copy_options::overwrite_existing,
                             ec);
  if (ec) return fail("cannot copy the network");
  const hid_t f = H5Fopen(argv[2], H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0) return fail("cannot open the copy");
  if (mode == "extra-layer") {
    if (H5Ocopy(f, "dense_3", f, "dense_4", H5P_DEFAULT, H5P_DEFAULT) < 0)
      return fail("cannot copy dense_3");
    const hid_t a = H5Aopen(f, "layer_names", H5P_DEFAULT);
    const hid_t t = H5Aget_type(a);
    const std::size_t size = H5Tget_size(t);
    std::vector<char> names(size * 4);
    H5Aread(a, t, names.data());
    H5Aclose(a);
    H5Adelete(f, "layer_names");
    names.resize(size * 5, 0);
    std::strncpy(names.data() + size * 4, "dense_4", size);
    const hsize_t n = 5;
    const hid_t sp = H5Screate_simple(1, &n, nullptr);
    const hid_t b = H5Acreate2(f, "layer_names", t, sp, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(b, t, names.data());
    H5Aclose(b);
    H5Sclose(sp);
    H5Tclose(t);
  } else if (mode == "scale" && argc == 5) {
    const double factor = std::strtod(argv[4], nullptr);
    const hid_t d = H5Dopen2(f, "dense_3/dense_3/kernel:0", H5P_DEFAULT);
    std::vector<float> w(21 * 3);
    H5Dread(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, w.data());
    for (float& x : w) x = static_cast<float>(x * factor);
    H5Dwrite(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, w.data());
    H5Dclose(d);
  } else {
    return fail("unknown mode");
  }
  H5Fclose(f);
  return 0;
}
