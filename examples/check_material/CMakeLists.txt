# Builds main.cpp against brdfkit: -Dbrdfkit_DIR=<brdfkit build> (nothing installed), or
# -DCMAKE_PREFIX_PATH=<prefix> after `cmake --install`.
cmake_minimum_required(VERSION 3.25)
project(check_material LANGUAGES CXX)
find_package(brdfkit 0.1 CONFIG REQUIRED)
add_executable(check_material main.cpp)
target_link_libraries(check_material PRIVATE brdfkit::montecarlo)
