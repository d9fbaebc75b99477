# The applications: products built on the library's public headers (CI checks it: ctest
# layout_includes). apps/cli is the `raycontact` command line, apps/gait the gait program
# `raycontact-gait` with its study runner (apps/gait/study), apps/common what both use (the
# knee_r joint pose). Binaries go to <build>/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
add_subdirectory(cli)
add_subdirectory(gait)
