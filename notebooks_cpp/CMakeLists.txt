# Literate programs: each answers one question against the library and writes report.md plus
# plots (gnuplot) into notebooks_cpp/<name>/report/ when run as
#   cmake --build build --target notebooks
# (or build/notebooks_cpp/<name> <output_dir>).
set(BRDFKIT_NOTEBOOK_TARGETS)
