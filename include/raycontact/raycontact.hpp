#pragma once
/// The core library (mesh -> tree -> query -> contact): #include <raycontact/raycontact.hpp>.
/// The opt-in modules have their own umbrella headers: <raycontact/synthetic.hpp> (generated
/// geometry, the synthetic knee) and <raycontact/remeshing.hpp> (remeshing, subdivision).
#include "contact.hpp"
#include "core.hpp"
#include "execution.hpp"
#include "geometry.hpp"
#include "mesh.hpp"
#include "query.hpp"
#include "tree.hpp"
