# What the command-line tools share beyond the modules: where the checkout is
# (config/, scripts/, .venv/) and scripts/plot_results.py, run with the
# repository's .venv python (matplotlib is pinned there), for odamot-eval
# --plot and odamot-log-results --plot.
add_library(odamot_tool_support STATIC repository.cpp plot_script.cpp)
target_include_directories(odamot_tool_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(odamot_tool_support PUBLIC odamot::process)
target_compile_definitions(odamot_tool_support PRIVATE ODAMOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
odamot_target_defaults(odamot_tool_support)
