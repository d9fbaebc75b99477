#pragma once
/// The one version string of raycontact: CMake's project version, the Python package's and every
/// program's --version are read from here.
#define RAYCONTACT_VERSION_MAJOR 0
#define RAYCONTACT_VERSION_MINOR 13
#define RAYCONTACT_VERSION_PATCH 0
#define RAYCONTACT_VERSION "0.13.0"
