# Module `mujoco` (mujoco/include/raycontact/mujoco): cartilage contact as a MuJoCo passive force
# (issue 28 item 5). Header-only; needs MuJoCo (Debian libmujoco-dev 2.2). Built, installed and
# exported (raycontact::mujoco, find_package(raycontact COMPONENTS mujoco)) only where MuJoCo is
# found; the core never includes it. MuJoCo is found by its header and library rather than its
# CMake config: Debian's mujocoTargets.cmake (2.2.2-3) names /usr/include/libqhull_r/, which no
# package of its dependencies installs, and CMake refuses an imported target with a missing path.
find_path(RAYCONTACT_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(RAYCONTACT_MUJOCO_LIBRARY NAMES mujoco)
if(NOT RAYCONTACT_MUJOCO_INCLUDE_DIR OR NOT RAYCONTACT_MUJOCO_LIBRARY)
  message(STATUS "MuJoCo not found: module mujoco (the contact as a MuJoCo passive force) is left out "
                 "(apt-get install libmujoco-dev)")
  return()
endif()
add_library(raycontact_mujoco INTERFACE)
add_library(raycontact::mujoco ALIAS raycontact_mujoco)
set_target_properties(raycontact_mujoco PROPERTIES EXPORT_NAME mujoco)
target_include_directories(raycontact_mujoco INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                       $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
if(NOT RAYCONTACT_MUJOCO_INCLUDE_DIR STREQUAL "/usr/include")  # -isystem /usr/include breaks #include_next
  target_include_directories(raycontact_mujoco SYSTEM INTERFACE ${RAYCONTACT_MUJOCO_INCLUDE_DIR})
endif()
target_link_libraries(raycontact_mujoco INTERFACE raycontact ${RAYCONTACT_MUJOCO_LIBRARY})
install(DIRECTORY include/raycontact DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS raycontact_mujoco EXPORT raycontactMujocoTargets)
install(EXPORT raycontactMujocoTargets NAMESPACE raycontact:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/raycontact)
