# Reporting: time series -> CSV, PNG figures through gnuplot, comparison tables.
# gnuplot (Debian package gnuplot-nox) is needed at run time only, by RenderPng.
find_package(fmt REQUIRED)

add_library(hil_report STATIC
  time_series.cpp
  plot.cpp
  table.cpp
)
target_compile_features(hil_report PUBLIC cxx_std_20)
target_include_directories(hil_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_report PRIVATE fmt::fmt)

# The report of one rig run (self-contained HTML with embedded figures) and the index of runs.
add_library(hil_run_report STATIC
  run_report.cpp
)
target_compile_features(hil_run_report PUBLIC cxx_std_20)
target_include_directories(hil_run_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_run_report PRIVATE hil_report hil_file fmt::fmt)
