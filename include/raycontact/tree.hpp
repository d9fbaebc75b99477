#pragma once
/// Layer `tree`: bounding-volume fitting and the top-down tree builder.
#include "tree/build.hpp"
#include "tree/tree.hpp"
#include "tree/wide_tree.hpp"
