#pragma once
// A notebook's folders, as constants of its generated <name>_paths.cpp (cmake/BrdfkitPaths.cmake)
// and not -D flags, so that the notebook compiles the same in every clone and ccache finds it.
//   BRDFKIT_DATA_DIR:   the repository's data/
//   BRDFKIT_REPORT_DIR: notebooks_cpp/<name>/report, where the report goes by default
extern "C" const char brdfkit_notebook_data_dir[];
extern "C" const char brdfkit_notebook_report_dir[];
#define BRDFKIT_DATA_DIR brdfkit_notebook_data_dir
#define BRDFKIT_REPORT_DIR brdfkit_notebook_report_dir
