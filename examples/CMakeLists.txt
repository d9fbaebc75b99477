# Short examples of the library; each returns non-zero on a wrong answer and runs under ctest.
# examples/consumer is also built out of tree against the install (.ci/run); examples/python runs
# under ctest from python/CMakeLists.txt.
add_executable(raycontact_consumer_example consumer/main.cpp)
target_link_libraries(raycontact_consumer_example PRIVATE raycontact::raycontact raycontact_warnings)
if(RAYCONTACT_BUILD_TESTS)
  add_test(NAME example_consumer COMMAND raycontact_consumer_example)
endif()

# raycontact inside Simbody (issue 28): where Simbody is found.
if(TARGET raycontact_simbody)
  add_executable(raycontact_simbody_drop simbody_drop.cpp)
  target_link_libraries(raycontact_simbody_drop PRIVATE raycontact::simbody raycontact_warnings)
  if(RAYCONTACT_BUILD_TESTS)
    add_test(NAME example_simbody_drop COMMAND raycontact_simbody_drop)
  endif()
endif()

# raycontact inside MuJoCo (issue 28 item 5): the Lenhart knee pressed, where MuJoCo and the
# opensim module (the .osim's contact) are found.
if(TARGET raycontact_mujoco AND TARGET raycontact_opensim)
  add_executable(raycontact_mujoco_knee mujoco_knee.cpp)
  target_link_libraries(raycontact_mujoco_knee PRIVATE raycontact::mujoco raycontact::opensim raycontact_warnings)
  target_compile_definitions(raycontact_mujoco_knee PRIVATE RAYCONTACT_KNEE_DIR="${RAYCONTACT_KNEE_DIR}")
  if(RAYCONTACT_BUILD_TESTS)
    add_test(NAME example_mujoco_knee COMMAND raycontact_mujoco_knee ${RAYCONTACT_KNEE_DIR})
  endif()
endif()
