add_executable(raycontact_cli cli/raycontact_cli.cpp)
set_target_properties(raycontact_cli PROPERTIES OUTPUT_NAME raycontact)
target_link_libraries(raycontact_cli PRIVATE raycontact::raycontact raycontact_warnings)
install(TARGETS raycontact_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_executable(raycontact_consumer_example consumer/main.cpp)
target_link_libraries(raycontact_consumer_example PRIVATE raycontact::raycontact raycontact_warnings)

if(RAYCONTACT_BUILD_TESTS)
  # Examples run under ctest and fail on a wrong answer.
  set(demo_dir ${CMAKE_CURRENT_BINARY_DIR}/demo)
  add_test(NAME example_demo COMMAND raycontact_cli demo --quick --out ${demo_dir})
  add_test(NAME example_consumer COMMAND raycontact_consumer_example)
  add_test(NAME cli_contact_json COMMAND raycontact_cli contact --casting ${demo_dir}/layer.stl
           --target ${demo_dir}/sphere.stl --translate 0 0 0.5mm --min-proximity 0 --max-proximity 3mm
           --regions plane:0,0,0,1,0,0 --vtp ${demo_dir}/cli.vtp --json)
  set_tests_properties(cli_contact_json PROPERTIES DEPENDS example_demo
                       PASS_REGULAR_EXPRESSION "\"contacting_faces\": [1-9]")
  add_test(NAME cli_mesh_info COMMAND raycontact_cli mesh-info ${demo_dir}/layer.stl --against ${demo_dir}/sphere.stl)
  set_tests_properties(cli_mesh_info PROPERTIES DEPENDS example_demo PASS_REGULAR_EXPRESSION "boundary edges 192")
  add_test(NAME cli_rejects_bad_poisson COMMAND raycontact_cli contact --casting ${demo_dir}/layer.stl
           --target ${demo_dir}/sphere.stl --nu 0.5)
  set_tests_properties(cli_rejects_bad_poisson PROPERTIES DEPENDS example_demo
                       PASS_REGULAR_EXPRESSION "Poisson.s ratio must be in \\(-1, 0.5\\)")
endif()

# The gait example (issue 7): quasi-static knee mechanics over a walking cycle.
add_executable(gait gait/gait.cpp)
target_link_libraries(gait PRIVATE raycontact::raycontact raycontact_warnings)
target_compile_definitions(gait PRIVATE RAYCONTACT_GAIT_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/gait")
