# The mesh-density harness (paper Figures 6 and 7): no dependency beyond the library.
add_executable(raycontact_harness harness/raycontact_harness.cpp)
set_target_properties(raycontact_harness PROPERTIES OUTPUT_NAME raycontact-harness)
target_link_libraries(raycontact_harness PRIVATE raycontact::raycontact raycontact_warnings)
target_compile_definitions(raycontact_harness PRIVATE RAYCONTACT_KNEE_DIR="${RAYCONTACT_KNEE_DIR}"
                           RAYCONTACT_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_harness.py")
install(TARGETS raycontact_harness RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "raycontact: Google Benchmark not found, microbenchmarks are not built (apt-get install libbenchmark-dev)")
  return()
endif()
add_executable(raycontact_bench_core bench_core.cpp)
target_link_libraries(raycontact_bench_core PRIVATE raycontact::raycontact benchmark::benchmark raycontact_warnings)
target_compile_definitions(raycontact_bench_core PRIVATE RAYCONTACT_KNEE_DIR="${RAYCONTACT_KNEE_DIR}")
