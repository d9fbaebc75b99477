#pragma once
/// Layer `contact`: layers and pressure laws, the contact pair, evaluation, thickness, regions.
#include "contact/contact_pair.hpp"
#include "contact/depth.hpp"
#include "contact/evaluate.hpp"
#include "contact/evaluate_batch.hpp"
#include "contact/law_names.hpp"
#include "contact/plausibility.hpp"
#include "contact/layer.hpp"
#include "contact/pressure_law.hpp"
#include "contact/regions.hpp"
#include "contact/stiffness.hpp"
#include "contact/summary.hpp"
#include "contact/thickness.hpp"
