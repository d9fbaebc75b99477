# raycontact::cuda, the optional GPU component (cuda/include/raycontact/cuda/device_pair.hpp):
# configured only when CMake finds nvcc (or RAYCONTACT_CUDA=ON); nothing in include/ depends on it.
include(CheckLanguage)
if(RAYCONTACT_CUDA STREQUAL "OFF")
  return()
endif()
check_language(CUDA)
if(NOT CMAKE_CUDA_COMPILER)
  if(RAYCONTACT_CUDA STREQUAL "ON")
    message(FATAL_ERROR "RAYCONTACT_CUDA=ON but no CUDA compiler was found")
  endif()
  message(STATUS "raycontact: CUDA not found, raycontact::cuda is not built")
  return()
endif()
if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
  set(CMAKE_CUDA_ARCHITECTURES 90)  # H100 / H200; set -DCMAKE_CUDA_ARCHITECTURES=native elsewhere
endif()
enable_language(CUDA)
# src/device_pair.cu: the thin API; src/lbvh.cu: the GPU tree build; src/contact_kernels.cu: the
# contact kernels and their cub::BlockReduce reductions.
add_library(raycontact_cuda STATIC src/device_pair.cu src/lbvh.cu src/contact_kernels.cu kernels_compile_check.cu)
add_library(raycontact::cuda ALIAS raycontact_cuda)
set_target_properties(raycontact_cuda PROPERTIES EXPORT_NAME cuda)
target_include_directories(raycontact_cuda PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(raycontact_cuda PUBLIC raycontact)
target_compile_features(raycontact_cuda PRIVATE cuda_std_17)
set_target_properties(raycontact_cuda PROPERTIES POSITION_INDEPENDENT_CODE ON CUDA_RUNTIME_LIBRARY Static)
# std::numeric_limits, std::max and std::abs are constexpr host functions used by the shared kernels.
target_compile_options(raycontact_cuda PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr>)
# No fused multiply-adds: device arithmetic rounds like the host's, so hits agree bit for bit.
# Eigen 3.4 (host-only here) triggers nvcc note 20012 on its defaulted functions.
target_compile_options(raycontact_cuda PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--fmad=false -diag-suppress=20012>)
find_package(CUDAToolkit REQUIRED)
target_link_libraries(raycontact_cuda PUBLIC CUDA::cudart_static)
# Installed and exported as raycontact::cuda: find_package(raycontact COMPONENTS cuda).
install(DIRECTORY include/raycontact/cuda DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/raycontact)
install(TARGETS raycontact_cuda EXPORT raycontactCudaTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT raycontactCudaTargets NAMESPACE raycontact:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/raycontact)

find_package(doctest QUIET)
if(RAYCONTACT_BUILD_TESTS AND doctest_FOUND)
  add_executable(raycontact_cuda_tests tests/test_cuda.cpp)
  target_link_libraries(raycontact_cuda_tests PRIVATE raycontact_cuda doctest::doctest raycontact_warnings)
  target_compile_definitions(raycontact_cuda_tests PRIVATE
    RAYCONTACT_KNEE_DIR="${RAYCONTACT_KNEE_DIR}" RAYCONTACT_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}")
  # Without a GPU (CI) every case skips with a message and the test passes.
  add_test(NAME cuda_unit COMMAND raycontact_cuda_tests)
endif()
add_executable(raycontact_bench_cuda bench/bench_cuda.cpp)
target_link_libraries(raycontact_bench_cuda PRIVATE raycontact_support)
target_link_libraries(raycontact_bench_cuda PRIVATE raycontact_cuda raycontact_warnings)
