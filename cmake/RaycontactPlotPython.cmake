# The Python that writes the plots of the gait example and the harness: the first of
# RAYCONTACT_PLOT_PYTHON (set it to override), CMake's FindPython3 and /usr/bin/python3 that can
# import matplotlib. Found once at configure time, so a pyenv, conda or venv python3 first on PATH
# without matplotlib does not break the plots. Empty when none can: the programs then say what to do.
set(RAYCONTACT_PLOT_PYTHON "" CACHE FILEPATH "Python 3 with matplotlib for the plots (empty: search at configure time)")
if(NOT RAYCONTACT_PLOT_PYTHON)
  find_package(Python3 COMPONENTS Interpreter QUIET)
  set(raycontact_plot_candidates)
  if(Python3_FOUND)
    list(APPEND raycontact_plot_candidates "${Python3_EXECUTABLE}")
  endif()
  list(APPEND raycontact_plot_candidates /usr/bin/python3)
  foreach(py IN LISTS raycontact_plot_candidates)
    if(EXISTS "${py}")
      execute_process(COMMAND "${py}" -c "import matplotlib" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
      if(rc EQUAL 0)
        set(RAYCONTACT_PLOT_PYTHON "${py}" CACHE FILEPATH "Python 3 with matplotlib for the plots" FORCE)
        break()
      endif()
    endif()
  endforeach()
  if(RAYCONTACT_PLOT_PYTHON)
    message(STATUS "raycontact: plots with ${RAYCONTACT_PLOT_PYTHON}")
  else()
    message(STATUS "raycontact: no Python 3 with matplotlib (tried ${raycontact_plot_candidates}); plots are skipped "
                   "with a message (apt-get install python3-matplotlib, then re-run cmake)")
  endif()
endif()
