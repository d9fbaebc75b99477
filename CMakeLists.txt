cmake_minimum_required(VERSION 3.20)
# The version is RAYCONTACT_VERSION in include/raycontact/core/version.hpp (one string for CMake,
# the Python package and every program's --version).
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/raycontact/core/version.hpp raycontact_version_line
     REGEX "^#define RAYCONTACT_VERSION \"")
string(REGEX REPLACE ".*\"([0-9.]+)\".*" "\\1" raycontact_version "${raycontact_version_line}")
project(raycontact VERSION ${raycontact_version} LANGUAGES CXX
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
add_subdirectory(simbody)  # raycontact::simbody, where Simbody is found
add_subdirectory(mujoco)  # raycontact::mujoco, where MuJoCo is found
configure_package_config_file(cmake/raycontactConfig.cmake.in
  ${PROJECT_BINARY_DIR}/raycontactConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/raycontact)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/raycontactConfigVersion.cmake COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/raycontactConfig.cmake ${PROJECT_BINARY_DIR}/raycontactConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/raycontact)

if(RAYCONTACT_BUILD_TESTS)
  enable_testing()  # before cuda/: its GPU tests register with ctest too
endif()
add_subdirectory(support)  # raycontact_support: plot-script runner and timing for apps and benchmarks (not installed)
add_subdirectory(cuda)
if(RAYCONTACT_BUILD_TESTS)
  add_subdirectory(tests)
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
# Every command and subcommand of the programs answers --help (exit 0, every option listed) and
# --version (apps/check_help.py).
if(RAYCONTACT_BUILD_TESTS AND TARGET raycontact_cli AND TARGET raycontact_gait)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_FOUND)
    set(help_programs $<TARGET_FILE:raycontact_cli> $<TARGET_FILE:raycontact_gait>)
    if(TARGET raycontact_harness)
      list(APPEND help_programs $<TARGET_FILE:raycontact_harness>)
    endif()
    add_test(NAME apps_help COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/apps/check_help.py
             ${PROJECT_SOURCE_DIR} ${help_programs})
  endif()
endif()
set(RAYCONTACT_PYTHON "AUTO" CACHE STRING "Build the Python module: AUTO (if pybind11 and numpy are found), ON, OFF")
if(NOT RAYCONTACT_PYTHON STREQUAL "OFF")
  add_subdirectory(python)
  if(RAYCONTACT_PYTHON STREQUAL "ON" AND NOT TARGET raycontact_python)
    message(FATAL_ERROR "RAYCONTACT_PYTHON=ON but the Python module cannot be built (see above)")
  endif()
endif()
