add_executable(raycontact_cli cli/raycontact_cli.cpp)
set_target_properties(raycontact_cli PROPERTIES OUTPUT_NAME raycontact)
target_link_libraries(raycontact_cli PRIVATE raycontact::raycontact raycontact_warnings)
install(TARGETS raycontact_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET raycontact_opensim)  # joint-mechanics reads .osim models (pugixml)
  target_link_libraries(raycontact_cli PRIVATE raycontact::opensim)
  target_compile_definitions(raycontact_cli PRIVATE RAYCONTACT_HAVE_OPENSIM)
endif()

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
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_FOUND)  # pose files, flag combinations, units, --joint-zxy, --frame casting, zero contact
    add_test(NAME cli_input_checks COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_cli.py
             $<TARGET_FILE:raycontact_cli> ${RAYCONTACT_KNEE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_checks)
  endif()
  add_test(NAME cli_rejects_bad_poisson COMMAND raycontact_cli contact --casting ${demo_dir}/layer.stl
           --target ${demo_dir}/sphere.stl --nu 0.5)
  set_tests_properties(cli_rejects_bad_poisson PROPERTIES DEPENDS example_demo
                       PASS_REGULAR_EXPRESSION "Poisson.s ratio must be in \\(-1, 0.5\\)")
endif()

# The gait example (issue 7): quasi-static knee mechanics over a walking cycle.
add_executable(gait gait/gait.cpp)
target_link_libraries(gait PRIVATE raycontact::raycontact raycontact_warnings)
include(RaycontactPython)
target_compile_definitions(gait PRIVATE RAYCONTACT_GAIT_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/gait"
                           RAYCONTACT_KNEE_DIR="${RAYCONTACT_KNEE_DIR}" RAYCONTACT_PLOT_PYTHON="${RAYCONTACT_PLOT_PYTHON}")
# The real knee (--real-knee) reads OpenSim XML through pugixml (Debian libpugixml-dev), if found.
if(TARGET raycontact_opensim)
  target_link_libraries(gait PRIVATE raycontact::opensim)
  target_compile_definitions(gait PRIVATE RAYCONTACT_GAIT_OSIM)
else()
  message(STATUS "pugixml not found: the gait example is built without --real-knee")
endif()
# Studies (gait study ...): manifests in TOML through toml++ (Debian libtomlplusplus-dev), if found.
find_package(tomlplusplus QUIET)
if(TARGET tomlplusplus::tomlplusplus)
  target_link_libraries(gait PRIVATE tomlplusplus::tomlplusplus)
  target_compile_definitions(gait PRIVATE RAYCONTACT_GAIT_STUDY)
else()
  message(STATUS "toml++ not found: the gait example is built without studies (gait study)")
endif()
# Studies on the GPU (gait study run --gpu): the CUDA component, where it is built.
if(TARGET raycontact_cuda)
  target_link_libraries(gait PRIVATE raycontact::cuda)
  target_compile_definitions(gait PRIVATE RAYCONTACT_GAIT_CUDA)
endif()
install(TARGETS gait RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(RAYCONTACT_BUILD_TESTS)
  # The example's own model tests (ligament law, joint transforms, equilibrium, the .osim reader).
  find_package(doctest REQUIRED)
  add_executable(gait_tests gait/test_gait.cpp)
  target_link_libraries(gait_tests PRIVATE raycontact::raycontact doctest::doctest raycontact_warnings)
  target_include_directories(gait_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # helpers.hpp
  target_compile_definitions(gait_tests PRIVATE RAYCONTACT_KNEE_DIR="${RAYCONTACT_KNEE_DIR}"
                             RAYCONTACT_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/gait_tests_tmp")
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/gait_tests_tmp)
  if(TARGET raycontact_opensim)
    target_link_libraries(gait_tests PRIVATE raycontact::opensim)
    target_compile_definitions(gait_tests PRIVATE RAYCONTACT_GAIT_OSIM)
  endif()
  add_test(NAME gait_unit COMMAND gait_tests)
  if(TARGET tomlplusplus::tomlplusplus)
    add_executable(gait_study_tests gait/study/test_study.cpp)
    target_link_libraries(gait_study_tests PRIVATE raycontact::raycontact doctest::doctest tomlplusplus::tomlplusplus
                          raycontact_warnings)
    target_compile_definitions(gait_study_tests PRIVATE RAYCONTACT_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/gait_study_tmp")
    add_test(NAME gait_study_unit COMMAND gait_study_tests)
  endif()
  # CI smoke: a few frames of the cycle with every output, then a check of the CSV and files.
  set(gait_dir ${CMAKE_CURRENT_BINARY_DIR}/gait_smoke)
  add_test(NAME gait_smoke COMMAND gait --frames 6 --out ${gait_dir})
  if(RAYCONTACT_PLOT_PYTHON)
    # The plots use the Python found at configure time, not the python3 first on PATH: a python3
    # without matplotlib (pyenv, conda, a venv) put first on PATH must not stop them.
    set(fake_dir ${CMAKE_CURRENT_BINARY_DIR}/python-without-matplotlib)
    file(WRITE ${fake_dir}/python3 "#!/bin/sh\necho \"ModuleNotFoundError: No module named 'matplotlib'\" >&2\nexit 1\n")
    file(CHMOD ${fake_dir}/python3 PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
    set(path_dir ${CMAKE_CURRENT_BINARY_DIR}/gait_path_python)
    add_test(NAME gait_plots_ignore_path_python
             COMMAND ${CMAKE_COMMAND} -E env "PATH=${fake_dir}:$ENV{PATH}" $<TARGET_FILE:gait> --frames 3 --quiet --out ${path_dir})
    add_test(NAME gait_plots_ignore_path_python_check COMMAND ${RAYCONTACT_PLOT_PYTHON} -c
             "import os, sys; sys.exit(0 if os.path.exists('${path_dir}/contact_forces.png') else 'no plot written')")
    set_tests_properties(gait_plots_ignore_path_python_check PROPERTIES DEPENDS gait_plots_ignore_path_python)
  endif()
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_FOUND)
    add_test(NAME gait_smoke_check COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gait/check_gait.py ${gait_dir})
    set_tests_properties(gait_smoke_check PROPERTIES DEPENDS gait_smoke)
    # The built-in knee's whole cycle against its targets (issue 14 item 7).
    set(gait_synthetic_dir ${CMAKE_CURRENT_BINARY_DIR}/gait_synthetic)
    add_test(NAME gait_synthetic COMMAND gait --no-vtp --no-plots --quiet --out ${gait_synthetic_dir})
    add_test(NAME gait_synthetic_targets COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gait/check_gait.py ${gait_synthetic_dir} --targets synthetic)
    set_tests_properties(gait_synthetic_targets PROPERTIES DEPENDS gait_synthetic)
    # Studies end to end: locally (plan, run, status, collect; --all equals chunked tasks), and on
    # a Slurm cluster when .ci/slurm.sh has started one (RAYCONTACT_SLURM=1; else skipped).
    if(TARGET tomlplusplus::tomlplusplus)
      foreach(mode local slurm)
        add_test(NAME gait_study_${mode} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gait/study/study_ci.py
                 ${mode} $<TARGET_FILE:gait> ${CMAKE_CURRENT_SOURCE_DIR}/gait/study/example.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/gait_study_${mode})
        set_tests_properties(gait_study_${mode} PROPERTIES SKIP_RETURN_CODE 77)
      endforeach()
    endif()
    # The real knee's walking cycle against the targets of issue 14 (a check of the printed
    # results, not a timed test).
    if(TARGET raycontact_opensim)
      set(gait_real_dir ${CMAKE_CURRENT_BINARY_DIR}/gait_real)
      add_test(NAME gait_real COMMAND gait --real-knee ${RAYCONTACT_KNEE_DIR} --no-vtp --quiet --out ${gait_real_dir})
      add_test(NAME gait_real_targets COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gait/check_gait.py ${gait_real_dir} --targets real)
      set_tests_properties(gait_real_targets PROPERTIES DEPENDS gait_real)
      add_test(NAME cli_joint_mechanics COMMAND ${Python3_EXECUTABLE}
               ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_joint_mechanics.py $<TARGET_FILE:raycontact_cli>
               ${RAYCONTACT_KNEE_DIR} ${gait_real_dir} ${CMAKE_CURRENT_BINARY_DIR}/cli_joint_mechanics)
      set_tests_properties(cli_joint_mechanics PROPERTIES DEPENDS gait_real)
    endif()
  endif()
endif()
