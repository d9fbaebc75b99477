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
