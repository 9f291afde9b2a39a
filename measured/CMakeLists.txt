# brdfkit::measured: tabulated BRDF data (MERL .binary, ASTM E1392, CSV, ALTA), Neural-BRDF
# networks (.h5), the virtual gonioreflectometer, and checks on measured data.
add_library(brdfkit_measured
  src/checks.cpp
  src/color.cpp
  src/formats.cpp
  src/gonio.cpp
  src/merl.cpp
  src/metal.cpp
  src/nbrdf.cpp
  src/nbrdf_forward.cpp)
add_library(brdfkit::measured ALIAS brdfkit_measured)
target_include_directories(brdfkit_measured PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(brdfkit_measured PUBLIC brdfkit::montecarlo
                      PRIVATE PkgConfig::BRDFKIT_HDF5 hwy::hwy $<BUILD_INTERFACE:brdfkit_options>)
# the network's sums in their inputs' order on every target: no fused multiply-add (the file's
# comment; NeuralBrdf.ForwardPassIsThePlainLoopsToTheBit)
set_source_files_properties(src/nbrdf_forward.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# nbrdf_forward.cpp is compiled once per Highway target; foreach_target.h finds the file again
# through this directory.
target_include_directories(brdfkit_measured PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# the source tree's data/ (color.cpp's last resort), generated so no source compiles it (ccache)
brdfkit_path_constants(brdfkit_measured measured_paths
  brdfkit_measured_source_data_dir "${CMAKE_SOURCE_DIR}/data")
brdfkit_install_module(brdfkit_measured measured)
