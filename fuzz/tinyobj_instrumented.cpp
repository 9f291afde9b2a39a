// tinyobjloader's implementation, compiled with this build's coverage instrumentation and
// sanitizers, for fuzz_obj only. Definitions in the executable come before those of the shared
// libtinyobjloader that brdfkit::render links, so mesh.cpp's calls land here: the fuzzer is
// guided through, and ASan watches, the parser that mesh.cpp's prechecks protect. The header is
// the one the shared library was built from (same Debian package, float real_t).
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>
