#pragma once
/// The whole library: #include <raycontact/raycontact.hpp>.
#include "contact.hpp"
#include "core.hpp"
#include "execution.hpp"
#include "geometry.hpp"
#include "mesh.hpp"
#include "query.hpp"
#include "tree.hpp"
