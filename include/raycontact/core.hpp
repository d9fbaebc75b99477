#pragma once
/// Layer `core`: configuration macros, errors, scalar traits.
#include "core/config.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "core/float_rounding.hpp"
#include "core/scalar_traits.hpp"
#include "core/version.hpp"
#include "core/warning.hpp"
