# Module `simbody` (simbody/include/raycontact/simbody): cartilage contact as a Simbody force
# element (issue 28). Header-only; needs Simbody (Debian libsimbody-dev). Built, installed and
# exported (raycontact::simbody, find_package(raycontact COMPONENTS simbody)) only when Simbody is
# found; the core never includes it.
find_package(Simbody CONFIG QUIET)
if(NOT Simbody_FOUND OR NOT TARGET SimTKsimbody)
  message(STATUS "Simbody not found: module simbody (the contact as a Simbody force) is left out "
                 "(apt-get install libsimbody-dev)")
  return()
endif()
add_library(raycontact_simbody INTERFACE)
add_library(raycontact::simbody ALIAS raycontact_simbody)
set_target_properties(raycontact_simbody PROPERTIES EXPORT_NAME simbody)
target_include_directories(raycontact_simbody INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(raycontact_simbody INTERFACE raycontact SimTKsimbody SimTKmath SimTKcommon)
if(TARGET raycontact_opensim)  # model_builder.hpp: an OpenSim model as a Simbody system
  target_link_libraries(raycontact_simbody INTERFACE raycontact_opensim)
endif()
install(DIRECTORY include/raycontact DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS raycontact_simbody EXPORT raycontactSimbodyTargets)
install(EXPORT raycontactSimbodyTargets NAMESPACE raycontact:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/raycontact)
