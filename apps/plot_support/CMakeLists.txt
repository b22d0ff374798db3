# The C++ tools' way to their figures: scripts/plot_results.py, run with the
# repository's .venv python (matplotlib is pinned there), for odamot-eval --plot
# and odamot-log-results --plot.
add_library(odamot_plot_support STATIC plot_script.cpp)
target_include_directories(odamot_plot_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(odamot_plot_support PUBLIC odamot::process)
target_compile_definitions(odamot_plot_support PRIVATE ODAMOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
odamot_target_defaults(odamot_plot_support)
