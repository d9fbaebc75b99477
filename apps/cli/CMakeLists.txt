# `raycontact`: contact, mesh-info, demo and joint-mechanics from the command line.
add_executable(raycontact_cli raycontact_cli.cpp)
set_target_properties(raycontact_cli PROPERTIES OUTPUT_NAME raycontact)
target_link_libraries(raycontact_cli PRIVATE raycontact::raycontact raycontact_support CLI11::CLI11 raycontact_warnings)
install(TARGETS raycontact_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET raycontact_opensim)  # joint-mechanics reads .osim models (pugixml)
  target_link_libraries(raycontact_cli PRIVATE raycontact::opensim)
  target_compile_definitions(raycontact_cli PRIVATE RAYCONTACT_HAVE_OPENSIM)
  if(TARGET raycontact_opensim_h5)  # joint-mechanics --h5 (HDF5)
    target_link_libraries(raycontact_cli PRIVATE raycontact::opensim_h5)
  endif()
  if(TARGET raycontact_simbody)  # forsim (Simbody)
    target_link_libraries(raycontact_cli PRIVATE raycontact::simbody)
    target_compile_definitions(raycontact_cli PRIVATE RAYCONTACT_HAVE_SIMBODY)
  endif()
endif()

if(RAYCONTACT_BUILD_TESTS)
  # The CLI's checks: its sphere demo against the closed form, then contact and mesh-info on the
  # demo's meshes; a wrong answer fails.
  set(demo_dir ${CMAKE_CURRENT_BINARY_DIR}/demo)
  add_test(NAME cli_demo COMMAND raycontact_cli demo --quick --out ${demo_dir})
  add_test(NAME cli_contact_json COMMAND raycontact_cli contact --casting ${demo_dir}/layer.stl
           --target ${demo_dir}/sphere.stl --translate 0 0 0.5mm --min-proximity 0 --max-proximity 3mm
           --regions plane:0,0,0,1,0,0 --vtp ${demo_dir}/cli.vtp --json)
  set_tests_properties(cli_contact_json PROPERTIES DEPENDS cli_demo
                       PASS_REGULAR_EXPRESSION "\"contacting_faces\": [1-9]")
  add_test(NAME cli_mesh_info COMMAND raycontact_cli mesh-info ${demo_dir}/layer.stl --against ${demo_dir}/sphere.stl)
  set_tests_properties(cli_mesh_info PROPERTIES DEPENDS cli_demo PASS_REGULAR_EXPRESSION "boundary edges 192")
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_FOUND AND TARGET raycontact_simbody)
    # `raycontact forsim` on JAM's passive flexion and anterior laxity settings against JAM's
    # results over their whole motion (issue 28's targets; about 50 s and 25 s in Release)
    add_test(NAME cli_forsim COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_forsim.py
             $<TARGET_FILE:raycontact_cli> ${RAYCONTACT_KNEE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/forsim 0)
    add_test(NAME cli_forsim_laxity COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_forsim.py
             $<TARGET_FILE:raycontact_cli> ${RAYCONTACT_KNEE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/forsim_laxity 0
             anterior_laxity)
    # the third: muscle inputs, with compliant tendons and activation dynamics (about 35 s)
    add_test(NAME cli_forsim_isometric COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_forsim.py
             $<TARGET_FILE:raycontact_cli> ${RAYCONTACT_KNEE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/forsim_isometric 0
             isometric_extension)
  endif()
  if(Python3_FOUND)  # pose files, flag combinations, units, --joint-zxy, --frame casting, zero contact
    add_test(NAME cli_input_checks COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.py
             $<TARGET_FILE:raycontact_cli> ${RAYCONTACT_KNEE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_checks)
  endif()
  # JointMechanicsTool's .h5 (issue 27): the layout JAM's reader expects, against JAM's own file,
  # and JAM's ligaments on JAM's coordinates (data/jam-resources). Needs HDF5 and h5py.
  if(TARGET raycontact_opensim_h5 AND RAYCONTACT_PLOT_PYTHON)
    execute_process(COMMAND ${RAYCONTACT_PLOT_PYTHON} -c "import h5py" RESULT_VARIABLE no_h5py
                    OUTPUT_QUIET ERROR_QUIET)
    if(no_h5py EQUAL 0)
      add_test(NAME jam_h5_layout COMMAND ${RAYCONTACT_PLOT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_jam_h5.py
               $<TARGET_FILE:raycontact_cli> ${RAYCONTACT_KNEE_DIR} ${PROJECT_SOURCE_DIR}/data/jam-resources
               ${CMAKE_CURRENT_BINARY_DIR}/jam_h5_layout)
      # item 3, the package's reader, where the Python module is built (else skipped)
      set_tests_properties(jam_h5_layout PROPERTIES ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
    else()
      message(STATUS "h5py not found for ${RAYCONTACT_PLOT_PYTHON}: ctest jam_h5_layout left out (apt-get install python3-h5py)")
    endif()
  endif()
  # JAM's own ParaView state files of its walking example load our JAM-layout VTP files
  # (issue 27): data/lenhart2015/joint_mechanics/paraview_state_references.json. Needs numpy.
  if(TARGET raycontact_opensim AND RAYCONTACT_PLOT_PYTHON)
    add_test(NAME jam_paraview_states COMMAND ${RAYCONTACT_PLOT_PYTHON}
             ${CMAKE_CURRENT_SOURCE_DIR}/check_jam_paraview_states.py $<TARGET_FILE:raycontact_cli>
             ${RAYCONTACT_KNEE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/jam_paraview_states)
  endif()
  add_test(NAME cli_rejects_bad_poisson COMMAND raycontact_cli contact --casting ${demo_dir}/layer.stl
           --target ${demo_dir}/sphere.stl --nu 0.5)
  set_tests_properties(cli_rejects_bad_poisson PROPERTIES DEPENDS cli_demo
                       PASS_REGULAR_EXPRESSION "Poisson.s ratio must be in \\(-1, 0.5\\)")
endif()
