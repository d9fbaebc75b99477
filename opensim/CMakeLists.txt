# Module `opensim` (opensim/include/raycontact/opensim): .osim models, .mot/.sto tables,
# kinematics, wrapping, Smith2018 contact definitions, joint mechanics. Header-only; needs pugixml
# (Debian libpugixml-dev). Built, installed and exported (raycontact::opensim,
# find_package(raycontact COMPONENTS opensim)) only when pugixml is found; the core never
# includes it.
find_package(pugixml QUIET)
if(NOT TARGET pugixml::pugixml)
  message(STATUS "pugixml not found: module opensim (joint-mechanics, the gait's --real-knee) is left out")
  return()
endif()
add_library(raycontact_opensim INTERFACE)
add_library(raycontact::opensim ALIAS raycontact_opensim)
set_target_properties(raycontact_opensim PROPERTIES EXPORT_NAME opensim)
target_include_directories(raycontact_opensim INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(raycontact_opensim INTERFACE raycontact pugixml::pugixml)
install(DIRECTORY include/raycontact DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS raycontact_opensim EXPORT raycontactOpensimTargets)
install(EXPORT raycontactOpensimTargets NAMESPACE raycontact:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/raycontact)

# JointMechanicsTool's .h5 output (raycontact/opensim/jam_h5.hpp, installed with the headers):
# target raycontact::opensim_h5 for this build's tools and tests, where CMake finds HDF5's C
# library (Debian libhdf5-dev; FindHDF5 needs the C language). It is not exported: a consumer
# includes jam_h5.hpp and links HDF5 itself (find_package(HDF5 COMPONENTS C), HDF5::HDF5).
# Without HDF5 the tools write .sto and .csv only and refuse --h5 by name.
include(CheckLanguage)
check_language(C)
if(CMAKE_C_COMPILER)
  enable_language(C)
  find_package(HDF5 COMPONENTS C QUIET)
endif()
if(HDF5_FOUND AND TARGET HDF5::HDF5)
  add_library(raycontact_opensim_h5 INTERFACE)
  add_library(raycontact::opensim_h5 ALIAS raycontact_opensim_h5)
  target_link_libraries(raycontact_opensim_h5 INTERFACE raycontact_opensim HDF5::HDF5)
  target_compile_definitions(raycontact_opensim_h5 INTERFACE RAYCONTACT_HAVE_HDF5)
else()
  message(STATUS "HDF5 (C) not found: joint mechanics write no .h5 (apt-get install libhdf5-dev)")
endif()
