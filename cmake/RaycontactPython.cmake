# raycontact_python_that_imports(VAR MODULES): VAR = the first of FindPython3's interpreter and
# /usr/bin/python3 that can `import MODULES` (e.g. "numpy, pybind11"), else empty. A pyenv, conda
# or venv python3 first on PATH often lacks Debian's packages: it is tried, then passed over.
function(raycontact_python_that_imports var modules)
  find_package(Python3 COMPONENTS Interpreter QUIET)
  set(candidates)
  if(Python3_FOUND)
    list(APPEND candidates "${Python3_EXECUTABLE}")
  endif()
  list(APPEND candidates /usr/bin/python3)
  foreach(py IN LISTS candidates)
    if(EXISTS "${py}")
      execute_process(COMMAND "${py}" -c "import ${modules}" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
      if(rc EQUAL 0)
        set(${var} "${py}" PARENT_SCOPE)
        return()
      endif()
    endif()
  endforeach()
  set(${var} "" PARENT_SCOPE)
endfunction()

# The Python that writes the plots of the gait example and the harness: RAYCONTACT_PLOT_PYTHON
# (set it to override), else the first that can import matplotlib, found once at configure time,
# so a python3 first on PATH without matplotlib does not break the plots. Empty when none can:
# the programs then say what to do.
set(RAYCONTACT_PLOT_PYTHON "" CACHE FILEPATH "Python 3 with matplotlib for the plots (empty: search at configure time)")
if(NOT RAYCONTACT_PLOT_PYTHON)
  raycontact_python_that_imports(found matplotlib)
  if(found)
    set(RAYCONTACT_PLOT_PYTHON "${found}" CACHE FILEPATH "Python 3 with matplotlib for the plots" FORCE)
    message(STATUS "raycontact: plots with ${RAYCONTACT_PLOT_PYTHON}")
  else()
    message(STATUS "raycontact: no Python 3 with matplotlib; plots are skipped with a message "
                   "(apt-get install python3-matplotlib, then re-run cmake)")
  endif()
endif()
