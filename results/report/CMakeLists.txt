# The study report (docs/report.md): figures from a store as HTML or SVG. The
# muscle groups come from the store.
add_library(ss_report STATIC
  line_plot.cpp heat_map.cpp colours.cpp study_view.cpp axes.cpp study_plots.cpp axis_plots.cpp balance.cpp muscle_groups.cpp muscle_pairs.cpp html_page.cpp level_diagnostics.cpp posture_table.cpp
  stability_warnings.cpp refinement_plots.cpp report.cpp)
target_link_libraries(ss_report PUBLIC ss_results stancesweep_flags PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
