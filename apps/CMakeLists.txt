# The applications: products built on the library's public headers (CI checks it: ctest
# layout_includes). apps/cli is the `raycontact` command line, apps/gait the gait program
# `raycontact-gait` with its study runner (apps/gait/study), apps/common what both use (the
# knee_r joint pose). Binaries go to <build>/bin.
# Their command lines are parsed by CLI11 (Debian libcli11-dev); without it the apps are left out.
find_package(CLI11 2.1 CONFIG QUIET)
if(NOT TARGET CLI11::CLI11)
  message(WARNING "CLI11 not found (apt-get install libcli11-dev): the applications (apps/) are not built")
  return()
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
add_subdirectory(cli)
add_subdirectory(gait)

