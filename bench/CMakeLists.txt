# The mesh-density harness (paper Figures 6 and 7): the library and CLI11 (its command line).
find_package(CLI11 2.1 CONFIG QUIET)
if(TARGET CLI11::CLI11)
  add_executable(raycontact_harness harness/raycontact_harness.cpp)
  set_target_properties(raycontact_harness PROPERTIES OUTPUT_NAME raycontact-harness)
  target_link_libraries(raycontact_harness PRIVATE raycontact::raycontact raycontact_support CLI11::CLI11 raycontact_warnings)
  target_compile_definitions(raycontact_harness PRIVATE RAYCONTACT_KNEE_DIR="${RAYCONTACT_KNEE_DIR}"
                             RAYCONTACT_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot_harness.py")
  install(TARGETS raycontact_harness RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  if(TARGET raycontact_cuda)  # the GPU column of Figure 7
    target_link_libraries(raycontact_harness PRIVATE raycontact_cuda)
    target_compile_definitions(raycontact_harness PRIVATE RAYCONTACT_HAVE_CUDA)
  endif()
  if(RAYCONTACT_BUILD_TESTS)
    # CI smoke: the quick sweep on the synthetic knee, then a sanity check of its CSV.
    find_package(Python3 COMPONENTS Interpreter)
    set(harness_dir ${CMAKE_CURRENT_BINARY_DIR}/harness-quick)
    add_test(NAME harness_quick COMMAND raycontact_harness --quick --out ${harness_dir})
    if(Python3_FOUND)
      add_test(NAME harness_quick_check COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_harness.py ${harness_dir})
      set_tests_properties(harness_quick_check PROPERTIES DEPENDS harness_quick)
    endif()
  endif()
else()
  message(STATUS "CLI11 not found (apt-get install libcli11-dev): raycontact-harness is not built")
endif()

add_subdirectory(compare)

find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "raycontact: Google Benchmark not found, microbenchmarks are not built (apt-get install libbenchmark-dev)")
  return()
endif()
add_executable(raycontact_bench_core bench_core.cpp benchmark_main.cpp)
target_link_libraries(raycontact_bench_core PRIVATE raycontact::raycontact benchmark::benchmark raycontact_warnings)
target_compile_definitions(raycontact_bench_core PRIVATE RAYCONTACT_KNEE_DIR="${RAYCONTACT_KNEE_DIR}")
add_executable(raycontact_bench_density bench_density.cpp benchmark_main.cpp)
target_link_libraries(raycontact_bench_density PRIVATE raycontact::raycontact benchmark::benchmark raycontact_warnings)
if(TARGET raycontact_opensim)  # issue 18: joint mechanics of a 1,000-frame motion
  add_executable(raycontact_bench_joint_mechanics bench_joint_mechanics.cpp benchmark_main.cpp)
  target_link_libraries(raycontact_bench_joint_mechanics PRIVATE raycontact::opensim
                        benchmark::benchmark raycontact_warnings)
  target_compile_definitions(raycontact_bench_joint_mechanics PRIVATE
                             RAYCONTACT_KNEE_DIR="${RAYCONTACT_KNEE_DIR}"
                             RAYCONTACT_BENCH_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  if(TARGET raycontact_opensim_h5)  # issue 27: with ligaments, muscles and the .h5
    target_link_libraries(raycontact_bench_joint_mechanics PRIVATE raycontact::opensim_h5)
  endif()
endif()
