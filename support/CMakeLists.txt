# raycontact_support: what the applications (apps/) and the benchmarks (bench/, cuda/bench/) share
# and a simulator would not want: running their plotting scripts with the Python found at
# configure time (plot_script.hpp), the timing of repeated runs (timing.hpp), and finishing a CLI11
# parse (command_line.hpp; its users link CLI11::CLI11).
# Not installed, not exported; nothing in include/, cuda/ or python/ uses it.
include(RaycontactPython)
add_library(raycontact_support INTERFACE)
target_include_directories(raycontact_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(raycontact_support INTERFACE RAYCONTACT_PLOT_PYTHON="${RAYCONTACT_PLOT_PYTHON}")
