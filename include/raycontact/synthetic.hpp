#pragma once
/// Module `synthetic` (opt-in, beside the core): generated test and study geometry: the
/// built-in synthetic knee and its row mesher, height fields and sphere caps. The core never
/// includes it.
#include "synthetic/generate.hpp"
#include "synthetic/row_mesher.hpp"
#include "synthetic/synthetic_knee.hpp"
