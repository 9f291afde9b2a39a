#pragma once
// The data folders the tests read, as constants of the build's generated test_paths.cpp
// (cmake/BrdfkitPaths.cmake) and not -D flags, so that a test source compiles the same in every
// clone and ccache finds it.
//   BRDFKIT_DATA_DIR:   the repository's data/ (materials, measured data, nk tables, networks)
//   BRDFKIT_TEST_FILES: tests/data (test meshes; fuzz/: inputs the fuzzers found)
extern "C" const char brdfkit_test_data_dir[];
extern "C" const char brdfkit_test_files_dir[];
#define BRDFKIT_DATA_DIR brdfkit_test_data_dir
#define BRDFKIT_TEST_FILES brdfkit_test_files_dir
