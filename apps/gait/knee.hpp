#pragma once
// The gait program is a program on the library's knee-mechanics module: its names, in gait::.
#include <raycontact/knee.hpp>

namespace gait {
using namespace raycontact::knee;  // NOLINT(google-build-using-namespace): the program's own namespace
}  // namespace gait
