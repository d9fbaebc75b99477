cmake_minimum_required(VERSION 3.20)
project(raycontact VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Ray-cast OBB-tree collision detection and elastic-foundation cartilage contact")

if(NOT DEFINED PROJECT_IS_TOP_LEVEL)
  string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" PROJECT_IS_TOP_LEVEL)
endif()
option(RAYCONTACT_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(RAYCONTACT_BUILD_BENCHMARKS "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(RAYCONTACT_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
option(RAYCONTACT_BUILD_APPS "Build the applications (apps/: the raycontact CLI, raycontact-gait)" ${PROJECT_IS_TOP_LEVEL})
option(RAYCONTACT_WERROR "Treat warnings as errors on our own targets" OFF)
set(RAYCONTACT_CUDA "AUTO" CACHE STRING "Build the CUDA component: AUTO (if nvcc is found), ON, OFF")
set(RAYCONTACT_KNEE_DIR "${PROJECT_SOURCE_DIR}/data/lenhart2015" CACHE PATH
    "Folder of the Lenhart 2015 knee (shipped in data/lenhart2015; tests fail without it)")

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

add_library(raycontact INTERFACE)
add_library(raycontact::raycontact ALIAS raycontact)
target_include_directories(raycontact INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(raycontact INTERFACE cxx_std_17)
target_link_libraries(raycontact INTERFACE Eigen3::Eigen Threads::Threads)

# Warnings for our own targets only (never leaked to consumers).
add_library(raycontact_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(raycontact_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
  if(RAYCONTACT_WERROR)
    target_compile_options(raycontact_warnings INTERFACE -Werror)
  endif()
endif()

include(CMakePackageConfigHelpers)
install(DIRECTORY include/raycontact DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS raycontact EXPORT raycontactTargets)
install(EXPORT raycontactTargets NAMESPACE raycontact:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/raycontact)
add_subdirectory(opensim)  # raycontact::opensim, where pugixml is found
configure_package_config_file(cmake/raycontactConfig.cmake.in
  ${PROJECT_BINARY_DIR}/raycontactConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/raycontact)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/raycontactConfigVersion.cmake COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/raycontactConfig.cmake ${PROJECT_BINARY_DIR}/raycontactConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/raycontact)

if(RAYCONTACT_BUILD_TESTS)
  enable_testing()  # before cuda/: its GPU tests register with ctest too
endif()
add_subdirectory(cuda)
if(RAYCONTACT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(RAYCONTACT_BUILD_APPS OR RAYCONTACT_BUILD_BENCHMARKS)
  add_subdirectory(support)  # raycontact_support: the plot-script runner (not installed)
endif()
if(RAYCONTACT_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(RAYCONTACT_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(RAYCONTACT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
set(RAYCONTACT_PYTHON "AUTO" CACHE STRING "Build the Python module: AUTO (if pybind11 and numpy are found), ON, OFF")
if(NOT RAYCONTACT_PYTHON STREQUAL "OFF")
  add_subdirectory(python)
  if(RAYCONTACT_PYTHON STREQUAL "ON" AND NOT TARGET raycontact_python)
    message(FATAL_ERROR "RAYCONTACT_PYTHON=ON but the Python module cannot be built (see above)")
  endif()
endif()
