find_package(doctest REQUIRED)

add_executable(raycontact_tests
  test_main.cpp test_execution.cpp test_geometry.cpp test_query.cpp test_io.cpp test_contact.cpp test_diagnostics.cpp
  test_synthetic.cpp test_remesh.cpp test_bad_input.cpp test_stiffness.cpp test_plausibility.cpp test_packet.cpp)
target_link_libraries(raycontact_tests PRIVATE raycontact::raycontact doctest::doctest raycontact_warnings)
target_compile_definitions(raycontact_tests PRIVATE
  RAYCONTACT_KNEE_DIR="${RAYCONTACT_KNEE_DIR}" RAYCONTACT_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  RAYCONTACT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
add_test(NAME unit COMMAND raycontact_tests)

# Every public header compiles on its own: one generated translation unit per header (a compile
# check only: RAYCONTACT_HEADER_CHECK=OFF leaves it out, e.g. in a sanitizer build).
option(RAYCONTACT_HEADER_CHECK "Compile every public header on its own" ON)
file(GLOB_RECURSE RAYCONTACT_HEADERS RELATIVE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/include/raycontact/*.hpp)
if(TARGET raycontact_opensim)  # the module's own root, opensim/include
  file(GLOB_RECURSE opensim_headers RELATIVE ${PROJECT_SOURCE_DIR}/opensim/include
       ${PROJECT_SOURCE_DIR}/opensim/include/raycontact/*.hpp)
  list(APPEND RAYCONTACT_HEADERS ${opensim_headers})
endif()
if(TARGET raycontact_simbody)  # simbody/include
  file(GLOB_RECURSE simbody_headers RELATIVE ${PROJECT_SOURCE_DIR}/simbody/include
       ${PROJECT_SOURCE_DIR}/simbody/include/raycontact/*.hpp)
  list(APPEND RAYCONTACT_HEADERS ${simbody_headers})
endif()
if(TARGET raycontact_mujoco)  # mujoco/include
  file(GLOB_RECURSE mujoco_headers RELATIVE ${PROJECT_SOURCE_DIR}/mujoco/include
       ${PROJECT_SOURCE_DIR}/mujoco/include/raycontact/*.hpp)
  list(APPEND RAYCONTACT_HEADERS ${mujoco_headers})
endif()
set(header_tus)
if(NOT RAYCONTACT_HEADER_CHECK)
  set(RAYCONTACT_HEADERS)
endif()
foreach(h IN LISTS RAYCONTACT_HEADERS)
  # Internal headers; and raycontact/knee.hpp, whose headers raycontact/knee/cycle.hpp's unit
  # already compiles together (cycle.hpp includes every one of them), 42 s for nothing.
  if(h MATCHES "/detail/" OR h STREQUAL "raycontact/knee.hpp")
    continue()
  endif()
  if(h STREQUAL "raycontact/opensim/jam_h5.hpp" AND NOT TARGET raycontact_opensim_h5)
    continue()  # needs HDF5
  endif()
  if(h MATCHES "raycontact/simbody/" AND NOT h STREQUAL "raycontact/simbody/contact_force.hpp"
     AND NOT TARGET raycontact_opensim)
    continue()  # every simbody header but the contact force needs the opensim module
  endif()
  string(MAKE_C_IDENTIFIER "${h}" id)
  set(tu ${CMAKE_CURRENT_BINARY_DIR}/headers/${id}.cpp)
  file(WRITE ${tu}.in "#include <${h}>\n#include <${h}>  // include guard works\n")
  configure_file(${tu}.in ${tu} COPYONLY)
  list(APPEND header_tus ${tu})
endforeach()
if(header_tus)
  add_library(raycontact_header_check OBJECT ${header_tus})
  target_link_libraries(raycontact_header_check PRIVATE raycontact::raycontact raycontact_warnings)
endif()
if(TARGET raycontact_simbody AND header_tus)
  target_link_libraries(raycontact_header_check PRIVATE raycontact::simbody)
endif()
if(TARGET raycontact_mujoco AND header_tus)
  target_link_libraries(raycontact_header_check PRIVATE raycontact::mujoco)
endif()
if(TARGET raycontact_opensim)
  if(header_tus)
    target_link_libraries(raycontact_header_check PRIVATE raycontact::opensim)
    if(TARGET raycontact_opensim_h5)
      target_link_libraries(raycontact_header_check PRIVATE raycontact::opensim_h5)
    endif()
  endif()
  target_sources(raycontact_tests PRIVATE test_opensim.cpp test_joint_mechanics.cpp test_muscle.cpp)
  target_link_libraries(raycontact_tests PRIVATE raycontact::opensim)
  target_compile_definitions(raycontact_tests PRIVATE RAYCONTACT_OPENSIM)
  if(TARGET raycontact_opensim_h5)
    target_link_libraries(raycontact_tests PRIVATE raycontact::opensim_h5)
  endif()
endif()

# libFuzzer targets for the mesh readers (clang only): -DRAYCONTACT_FUZZ=ON.
option(RAYCONTACT_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(RAYCONTACT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RAYCONTACT_FUZZ needs clang (libFuzzer)")
  endif()
  foreach(r stl obj vtp)
    add_executable(raycontact_fuzz_${r} fuzz/fuzz_reader.cpp)
    target_link_libraries(raycontact_fuzz_${r} PRIVATE raycontact::raycontact)
    target_compile_definitions(raycontact_fuzz_${r} PRIVATE RAYCONTACT_FUZZ_FORMAT=${r})
    target_compile_options(raycontact_fuzz_${r} PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
    target_link_options(raycontact_fuzz_${r} PRIVATE -fsanitize=fuzzer,address,undefined)
  endforeach()
endif()

# The include rules (tests/layout/check_layout.py): the library, bindings and benchmarks never
# include apps/ or examples/, apps include only public headers, layers only the layers below.
# The self-test plants one violation of each rule in a copy of the tree and must catch them all.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME layout_includes COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_layout.py ${PROJECT_SOURCE_DIR})
  add_test(NAME layout_includes_self_test COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layout/check_layout.py --self-test)
endif()

# The Simbody force element (issue 28), where Simbody is found: its own test binary.
if(TARGET raycontact_simbody)
  add_executable(raycontact_simbody_tests simbody/test_contact_force.cpp)
  target_link_libraries(raycontact_simbody_tests PRIVATE raycontact::simbody doctest::doctest raycontact_warnings)
  if(TARGET raycontact_opensim)
    target_sources(raycontact_simbody_tests PRIVATE simbody/test_model_builder.cpp simbody/test_forsim.cpp)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")  # g++ 12's -Wfree-nonheap-object false positive on a
      # std::vector<double> inlined from opensim's spline reader into this unit (not in other units)
      set_source_files_properties(simbody/test_model_builder.cpp PROPERTIES COMPILE_OPTIONS -Wno-free-nonheap-object)
    endif()
    target_compile_definitions(raycontact_simbody_tests PRIVATE RAYCONTACT_KNEE_DIR="${RAYCONTACT_KNEE_DIR}")
  endif()
  add_test(NAME simbody_contact_force COMMAND raycontact_simbody_tests "-tce=forsim*,dynamic MRI*")
  if(TARGET raycontact_opensim)
    # JAM's passive flexion on Simbody over its first 0.2 s (5 of JAM's reports, about 8 s in
    # Release; cli_forsim runs 0.5 s); RAYCONTACT_FORSIM_STOP=2.5 runs the whole 0-90 deg motion.
    add_test(NAME simbody_forsim COMMAND raycontact_simbody_tests "-tc=forsim*")
    # Issue 28 item 4: the three dynamic-MRI conditions (5 s each at JAM's accuracy 1e-2, compliant
    # tendons: about 35 s in all) against the measured bone poses; prints the RMS per coordinate and writes
    # dynamic_mri_comparison.csv (apps/cli/plot_dynamic_mri.py plots it).
    add_test(NAME simbody_dynamic_mri COMMAND raycontact_simbody_tests "-tc=dynamic MRI*")
  endif()
endif()

# The MuJoCo passive force (issue 28 item 5), where MuJoCo is found.
if(TARGET raycontact_mujoco)
  add_executable(raycontact_mujoco_tests test_main.cpp mujoco/test_passive_contact.cpp)
  target_link_libraries(raycontact_mujoco_tests PRIVATE raycontact::mujoco doctest::doctest raycontact_warnings)
  add_test(NAME mujoco_passive_contact COMMAND raycontact_mujoco_tests)
endif()
