# The gait program `raycontact-gait`: quasi-static knee mechanics over a walking cycle, and its
# study runner (`raycontact-gait study ...`, apps/gait/study).
add_executable(raycontact_gait gait.cpp)
set_target_properties(raycontact_gait PROPERTIES OUTPUT_NAME raycontact-gait)
target_link_libraries(raycontact_gait PRIVATE raycontact::raycontact raycontact_support CLI11::CLI11
                      raycontact_warnings)
target_compile_definitions(raycontact_gait PRIVATE RAYCONTACT_GAIT_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                           RAYCONTACT_KNEE_DIR="${RAYCONTACT_KNEE_DIR}")
# The real knee (--real-knee) reads OpenSim XML through pugixml (Debian libpugixml-dev), if found.
if(TARGET raycontact_opensim)
  target_link_libraries(raycontact_gait PRIVATE raycontact::opensim)
  target_compile_definitions(raycontact_gait PRIVATE RAYCONTACT_GAIT_OSIM)
  if(TARGET raycontact_opensim_h5)  # --h5
    target_link_libraries(raycontact_gait PRIVATE raycontact::opensim_h5)
  endif()
else()
  message(STATUS "pugixml not found: the gait program is built without --real-knee")
endif()
# Studies (raycontact-gait study ...): manifests in TOML through toml++ (Debian libtomlplusplus-dev), if found.
find_package(tomlplusplus QUIET)
if(TARGET tomlplusplus::tomlplusplus)
  target_link_libraries(raycontact_gait PRIVATE tomlplusplus::tomlplusplus)
  target_compile_definitions(raycontact_gait PRIVATE RAYCONTACT_GAIT_STUDY)
else()
  message(STATUS "toml++ not found: the gait program is built without studies (raycontact-gait study)")
endif()
install(TARGETS raycontact_gait RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Studies on the GPU (raycontact-gait study run --gpu): a module the program loads when asked
# (study/gpu_module.hpp), built with the CUDA component by `cmake --build` but not by
# `--target raycontact_gait`, so the main job never compiles CUDA. Beside the binary in the
# build tree, in lib/raycontact/ when installed.
if(TARGET raycontact_cuda AND TARGET tomlplusplus::tomlplusplus)
  add_library(raycontact_gait_gpu MODULE study/gpu_module.cpp)
  set_target_properties(raycontact_gait_gpu PROPERTIES PREFIX "lib" OUTPUT_NAME raycontact_gait_gpu
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                        CXX_VISIBILITY_PRESET hidden)
  target_link_libraries(raycontact_gait_gpu PRIVATE raycontact::raycontact raycontact::cuda
                        raycontact_warnings)
  install(TARGETS raycontact_gait_gpu LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/raycontact)
endif()
if(TARGET tomlplusplus::tomlplusplus)
  target_link_libraries(raycontact_gait PRIVATE ${CMAKE_DL_LIBS})  # dlopen of the GPU module
endif()
if(RAYCONTACT_BUILD_TESTS)
  # The gait program's own model tests (ligament law, joint transforms, equilibrium, the .osim reader).
  find_package(doctest REQUIRED)
  add_executable(gait_tests test_gait.cpp)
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
    add_executable(gait_study_tests study/test_study.cpp)
    target_link_libraries(gait_study_tests PRIVATE raycontact::raycontact doctest::doctest tomlplusplus::tomlplusplus
                          raycontact_warnings)
    target_compile_definitions(gait_study_tests PRIVATE RAYCONTACT_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/gait_study_tmp")
    add_test(NAME gait_study_unit COMMAND gait_study_tests)
  endif()
  # CI smoke: a few frames of the cycle with every output, then a check of the CSV and files.
  set(gait_dir ${CMAKE_CURRENT_BINARY_DIR}/gait_smoke)
  add_test(NAME gait_smoke COMMAND raycontact_gait --frames 6 --out ${gait_dir})
  # A bad RAYCONTACT_SIMD is a clear error naming the variable (BAD_INPUT 90), not a crash.
  add_test(NAME gait_bad_simd_env COMMAND raycontact_gait --frames 2 --no-vtp --no-plots --quiet
           --out ${CMAKE_CURRENT_BINARY_DIR}/gait_bad_simd_env)
  set_tests_properties(gait_bad_simd_env PROPERTIES ENVIRONMENT RAYCONTACT_SIMD=avx3
                       PASS_REGULAR_EXPRESSION "environment variable RAYCONTACT_SIMD: unknown SIMD path 'avx3'")
  if(RAYCONTACT_PLOT_PYTHON)
    # The plots use the Python found at configure time, not the python3 first on PATH: a python3
    # without matplotlib (pyenv, conda, a venv) put first on PATH must not stop them.
    set(fake_dir ${CMAKE_CURRENT_BINARY_DIR}/python-without-matplotlib)
    file(WRITE ${fake_dir}/python3 "#!/bin/sh\necho \"ModuleNotFoundError: No module named 'matplotlib'\" >&2\nexit 1\n")
    file(CHMOD ${fake_dir}/python3 PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
    set(path_dir ${CMAKE_CURRENT_BINARY_DIR}/gait_path_python)
    add_test(NAME gait_plots_ignore_path_python
             COMMAND ${CMAKE_COMMAND} -E env "PATH=${fake_dir}:$ENV{PATH}" $<TARGET_FILE:raycontact_gait> --frames 3 --quiet --out ${path_dir})
    add_test(NAME gait_plots_ignore_path_python_check COMMAND ${RAYCONTACT_PLOT_PYTHON} -c
             "import os, sys; sys.exit(0 if os.path.exists('${path_dir}/contact_forces.png') else 'no plot written')")
    set_tests_properties(gait_plots_ignore_path_python_check PROPERTIES DEPENDS gait_plots_ignore_path_python)
  endif()
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_FOUND)
    add_test(NAME gait_smoke_check COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_gait.py ${gait_dir})
    set_tests_properties(gait_smoke_check PROPERTIES DEPENDS gait_smoke)
    # The built-in knee's whole cycle against its targets (issue 14 item 7).
    set(gait_synthetic_dir ${CMAKE_CURRENT_BINARY_DIR}/gait_synthetic)
    add_test(NAME gait_synthetic COMMAND raycontact_gait --no-vtp --no-plots --quiet --out ${gait_synthetic_dir})
    add_test(NAME gait_synthetic_targets COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_gait.py ${gait_synthetic_dir} --targets synthetic)
    set_tests_properties(gait_synthetic_targets PROPERTIES DEPENDS gait_synthetic)
    # Studies end to end: locally (plan, run, status, collect; --all equals chunked tasks), and on
    # a Slurm cluster when .ci/slurm.sh has started one (RAYCONTACT_SLURM=1; else skipped).
    if(TARGET tomlplusplus::tomlplusplus)
      foreach(mode local slurm)
        add_test(NAME gait_study_${mode} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/study/study_ci.py
                 ${mode} $<TARGET_FILE:raycontact_gait> ${CMAKE_CURRENT_SOURCE_DIR}/study/example.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/gait_study_${mode})
        set_tests_properties(gait_study_${mode} PROPERTIES SKIP_RETURN_CODE 77)
      endforeach()
    endif()
    # The real knee's walking cycle against the targets of issue 14 (a check of the printed
    # results, not a timed test).
    if(TARGET raycontact_opensim)
      set(gait_real_dir ${CMAKE_CURRENT_BINARY_DIR}/gait_real)
      add_test(NAME gait_real COMMAND raycontact_gait --real-knee ${RAYCONTACT_KNEE_DIR} --no-vtp --quiet --out ${gait_real_dir})
      add_test(NAME gait_real_targets COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_gait.py ${gait_real_dir} --targets real)
      set_tests_properties(gait_real_targets PROPERTIES DEPENDS gait_real)
      # The same cycle against OpenSim JAM's own COMAK solution (issue 26): RMSEs and peaks printed,
      # bounded (data/lenhart2015/comak/, the contact along COMAK's kinematics by joint-mechanics).
      add_test(NAME gait_real_vs_comak COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare_comak.py
               $<TARGET_FILE:raycontact_cli> ${RAYCONTACT_KNEE_DIR} ${gait_real_dir} ${CMAKE_CURRENT_BINARY_DIR}/gait_real_vs_comak)
      set_tests_properties(gait_real_vs_comak PROPERTIES DEPENDS gait_real)
      # A case held back from the tuning: JAM's walking example with its muscle-weight settings
      # (comak_settings_muscle_weights.xml: 14 Constant weights), run as a JAM user runs it
      # (`raycontact-gait comak SETTINGS.xml`) and compared with COMAK's own solution of it.
      set(gait_weights_dir ${CMAKE_CURRENT_BINARY_DIR}/gait_comak_muscle_weights)
      set(weights_data ${RAYCONTACT_KNEE_DIR}/comak/muscle_weights)
      add_test(NAME gait_comak_muscle_weights COMMAND raycontact_gait comak
               ${weights_data}/comak_settings_muscle_weights.xml --out ${gait_weights_dir} --no-vtp --no-plots --quiet)
      add_test(NAME gait_comak_muscle_weights_vs_comak COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare_comak.py
               $<TARGET_FILE:raycontact_cli> ${RAYCONTACT_KNEE_DIR} ${gait_weights_dir}
               ${CMAKE_CURRENT_BINARY_DIR}/gait_comak_muscle_weights_vs_comak
               --comak ${weights_data} --prefix walking_muscle_weights)
      set_tests_properties(gait_comak_muscle_weights_vs_comak PROPERTIES DEPENDS gait_comak_muscle_weights)
      # `comak SETTINGS.xml` on the shipped settings is --real-knee, byte for byte.
      set(gait_comak_dir ${CMAKE_CURRENT_BINARY_DIR}/gait_comak_walking)
      set(comak_h5)
      if(TARGET raycontact_opensim_h5)
        set(comak_h5 --h5)  # joint_mechanics.h5 with /comak (checked by jam_plot_lookups)
      endif()
      add_test(NAME gait_comak_walking COMMAND raycontact_gait comak ${RAYCONTACT_KNEE_DIR}/comak/comak_settings.xml
               --out ${gait_comak_dir} --no-vtp --no-plots --quiet ${comak_h5})
      add_test(NAME gait_comak_equals_real_knee COMMAND ${CMAKE_COMMAND} -E compare_files
               ${gait_comak_dir}/gait.csv ${gait_real_dir}/gait.csv)
      set_tests_properties(gait_comak_equals_real_knee PROPERTIES DEPENDS "gait_comak_walking;gait_real")
      # The settings' inputs from the command line: the same settings cut at 1.5 s under another
      # prefix must walk COMAK's frames 1.21-1.50 s (30 at 0.01 s) into short_*.sto.
      set(gait_override_dir ${CMAKE_CURRENT_BINARY_DIR}/gait_comak_overrides)
      add_test(NAME gait_comak_overrides COMMAND raycontact_gait comak ${RAYCONTACT_KNEE_DIR}/comak/comak_settings.xml
               --stop 1.5 --results-prefix short --out ${gait_override_dir} --no-vtp --no-plots --quiet)
      add_test(NAME gait_comak_overrides_check COMMAND ${Python3_EXECUTABLE} -c
               "import csv, sys; d = sys.argv[1]; r = list(csv.DictReader(open(d + '/gait.csv'))); h = open(d + '/short_values.sto').read(); t = [float(x['time_s']) for x in r]; ok = len(r) == 30 and 'nRows=30' in h and abs(t[0] - 1.21) < 1e-9 and abs(t[-1] - 1.5) < 1e-9; print('frames', len(r), 'from', t[0], 'to', t[-1]); sys.exit(0 if ok else 'expected 30 frames 1.21-1.50 s in gait.csv and short_values.sto')"
               ${gait_override_dir})
      set_tests_properties(gait_comak_overrides_check PROPERTIES DEPENDS gait_comak_overrides)
      # A second model (issue 26 item 6): JAM's ACL-deficient Lenhart knee (lenhart2015_acld.osim)
      # walking the same trial through the same COMAK settings; every frame must converge.
      set(gait_acld_dir ${CMAKE_CURRENT_BINARY_DIR}/gait_comak_acld)
      add_test(NAME gait_comak_acld COMMAND raycontact_gait comak
               ${RAYCONTACT_KNEE_DIR}/comak/acld/comak_settings_acld.xml --out ${gait_acld_dir} --no-vtp --quiet)
      add_test(NAME gait_comak_acld_check COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_gait.py
               ${gait_acld_dir} --against-intact ${gait_real_dir})
      set_tests_properties(gait_comak_acld_check PROPERTIES DEPENDS "gait_comak_acld;gait_real")
      # Both knees from one settings file (issue 26 item 1): the Lenhart model with its right leg
      # mirrored onto the left (data/lenhart2015/make_bilateral.py, written into the build tree),
      # the right knee equal to the one-knee run, every frame of both converged.
      add_test(NAME gait_comak_both_knees COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_both_knees.py
               $<TARGET_FILE:raycontact_gait> $<TARGET_FILE:raycontact_cli> ${RAYCONTACT_KNEE_DIR} ${gait_real_dir}
               ${CMAKE_CURRENT_BINARY_DIR}/gait_comak_both_knees)
      set_tests_properties(gait_comak_both_knees PROPERTIES DEPENDS gait_real)
      add_test(NAME cli_joint_mechanics COMMAND ${Python3_EXECUTABLE}
               ${PROJECT_SOURCE_DIR}/apps/cli/check_joint_mechanics.py $<TARGET_FILE:raycontact_cli>
               ${RAYCONTACT_KNEE_DIR} ${gait_real_dir} ${CMAKE_CURRENT_BINARY_DIR}/cli_joint_mechanics)
      set_tests_properties(cli_joint_mechanics PROPERTIES DEPENDS gait_real)
      # JAM's walking plot script (generate_walking_results_plots.m) finds its columns in our
      # COMAK outputs and in joint-mechanics --jam-labels 2020 (issue 27).
      set(lookup_python ${Python3_EXECUTABLE})
      if(RAYCONTACT_PLOT_PYTHON)
        set(lookup_python ${RAYCONTACT_PLOT_PYTHON})  # Debian's, with h5py for the .h5 part
      endif()
      add_test(NAME jam_plot_lookups COMMAND ${lookup_python}
               ${PROJECT_SOURCE_DIR}/apps/cli/check_jam_plot_lookups.py $<TARGET_FILE:raycontact_cli>
               ${RAYCONTACT_KNEE_DIR} ${gait_comak_dir} ${CMAKE_CURRENT_BINARY_DIR}/jam_plot_lookups)
      set_tests_properties(jam_plot_lookups PROPERTIES DEPENDS gait_comak_walking)
    endif()
  endif()
endif()
