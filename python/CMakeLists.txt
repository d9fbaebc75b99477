# The Python module (issue 17): raycontact._core (pybind11) + the pure-Python package, assembled in
# ${CMAKE_CURRENT_BINARY_DIR}/raycontact so tests import it from the build tree, and installed into
# the interpreter's site-packages under CMAKE_INSTALL_PREFIX by `cmake --install`.
# The interpreter: the first of Python_EXECUTABLE (set it to override), FindPython3 and
# /usr/bin/python3 that can import numpy (a pyenv/conda python3 first on PATH may lack it).
include(RaycontactPython)  # raycontact_python_that_imports
if(NOT Python_EXECUTABLE)
  raycontact_python_that_imports(Python_EXECUTABLE "numpy, pybind11")
endif()
if(NOT Python_EXECUTABLE)
  message(STATUS "raycontact: no Python 3 with numpy and pybind11: the Python module is not built "
                 "(apt-get install python3-dev python3-numpy python3-pybind11)")
  return()
endif()
execute_process(COMMAND "${Python_EXECUTABLE}" -c "import pybind11; print(pybind11.get_cmake_dir())"
                OUTPUT_VARIABLE pybind11_dir OUTPUT_STRIP_TRAILING_WHITESPACE)
find_package(Python 3 COMPONENTS Interpreter Development.Module QUIET)
if(NOT Python_Development.Module_FOUND)
  message(STATUS "raycontact: no Python headers for ${Python_EXECUTABLE}: the Python module is not built "
                 "(apt-get install python3-dev)")
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET HINTS "${pybind11_dir}")
if(NOT pybind11_FOUND)
  message(STATUS "raycontact: pybind11 not found: the Python module is not built")
  return()
endif()
message(STATUS "raycontact: Python module for ${Python_EXECUTABLE}")

set(pkg ${CMAKE_CURRENT_BINARY_DIR}/raycontact)
pybind11_add_module(raycontact_python NO_EXTRAS src/module.cpp src/mesh.cpp src/contact.cpp src/tools.cpp
                    src/opensim.cpp)  # no LTO: plain -O2/-O3 like the rest
set_target_properties(raycontact_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${pkg})
target_link_libraries(raycontact_python PRIVATE raycontact::raycontact raycontact_warnings)
# pybind11's own headers trip -Wshadow/-Wconversion: keep ours on, theirs quiet.
target_compile_options(raycontact_python PRIVATE -Wno-shadow -Wno-conversion)
if(TARGET raycontact_opensim)  # joint_mechanics(model, motion)
  target_link_libraries(raycontact_python PRIVATE raycontact::opensim)
  target_compile_definitions(raycontact_python PRIVATE RAYCONTACT_PYTHON_OPENSIM)
endif()
if(TARGET raycontact_cuda)  # evaluate_many(device="cuda")
  target_link_libraries(raycontact_python PRIVATE raycontact_cuda)
  target_compile_definitions(raycontact_python PRIVATE RAYCONTACT_PYTHON_CUDA)
endif()
foreach(f __init__.py jam_h5.py _core.pyi py.typed)
  configure_file(raycontact/${f} ${pkg}/${f} COPYONLY)
endforeach()

# The interpreter's own site-packages when it lies under CMAKE_INSTALL_PREFIX (Debian's python3
# with /usr/local: lib/python3.X/dist-packages; a venv as the prefix: lib/python3.X/site-packages),
# else the posix_prefix layout under the prefix (then put it on PYTHONPATH).
execute_process(COMMAND "${Python_EXECUTABLE}" -c [=[
import os, sys, sysconfig
prefix = os.path.abspath(sys.argv[1])
site = sysconfig.get_path("platlib")
if os.path.commonpath([site, prefix]) != prefix:
    site = sysconfig.get_path("platlib", "posix_prefix", vars={"platbase": prefix, "base": prefix})
print(os.path.relpath(site, prefix))
]=] "${CMAKE_INSTALL_PREFIX}" OUTPUT_VARIABLE default_site_rel OUTPUT_STRIP_TRAILING_WHITESPACE)
set(RAYCONTACT_PYTHON_INSTALL_DIR "${default_site_rel}" CACHE STRING
    "Where cmake --install puts the raycontact package, relative to CMAKE_INSTALL_PREFIX")
install(TARGETS raycontact_python LIBRARY DESTINATION ${RAYCONTACT_PYTHON_INSTALL_DIR}/raycontact)
install(FILES raycontact/__init__.py raycontact/jam_h5.py raycontact/_core.pyi raycontact/py.typed
        DESTINATION ${RAYCONTACT_PYTHON_INSTALL_DIR}/raycontact)

if(RAYCONTACT_BUILD_TESTS)
  execute_process(COMMAND "${Python_EXECUTABLE}" -c "import pytest" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(rc EQUAL 0)
    set(env "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" "RAYCONTACT_KNEE_DIR=${RAYCONTACT_KNEE_DIR}")
    if(TARGET raycontact_cli)  # Python results against the CLI's
      list(APPEND env "RAYCONTACT_CLI=$<TARGET_FILE:raycontact_cli>")
    endif()
    add_test(NAME python_pytest COMMAND "${Python_EXECUTABLE}" -m pytest -q -p no:cacheprovider
             ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python_pytest PROPERTIES ENVIRONMENT "${env}" TIMEOUT 300)
    # Every README code block runs as written (tests/readme/check_readme.py): needs the
    # programs, this module and the OpenSim module (joint-mechanics): the README's own build.
    if(RAYCONTACT_BUILD_APPS AND TARGET raycontact_cli AND TARGET raycontact_opensim)
      add_test(NAME readme_blocks COMMAND "${Python_EXECUTABLE}"
               ${PROJECT_SOURCE_DIR}/tests/readme/check_readme.py ${PROJECT_SOURCE_DIR}/README.md
               ${PROJECT_BINARY_DIR})
      set_tests_properties(readme_blocks PROPERTIES TIMEOUT 1200)
    endif()
    execute_process(COMMAND "${Python_EXECUTABLE}" -c "import matplotlib" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
    if(rc EQUAL 0)  # the example script: sweep, plot, VTP; fails on a non-monotone or unloaded sweep
      add_test(NAME example_python COMMAND "${Python_EXECUTABLE}" ${PROJECT_SOURCE_DIR}/examples/python/knee_sweep.py
               ${CMAKE_CURRENT_BINARY_DIR}/example_python)
      set_tests_properties(example_python PROPERTIES ENVIRONMENT "${env}")
    endif()
  else()
    message(STATUS "raycontact: pytest not found: the Python tests are not registered (apt-get install python3-pytest)")
  endif()
endif()
