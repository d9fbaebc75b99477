#pragma once
#include <string>

#include "../core/error.hpp"
#include "triangle_mesh.hpp"

namespace raycontact {

/// Throws Error (naming `what` and the offending vertex) unless the mesh has faces and only
/// finite coordinates; called by everything that builds a tree or a contact pair.
template <class T>
void require_valid(const TriangleMesh<T>& mesh, const std::string& what) {
  if (mesh.empty()) throw Error(what + ": mesh has no faces");
  for (std::size_t i = 0; i < mesh.vertex_count(); ++i)
    if (!is_finite(mesh.vertices()[i]))
      throw Error(what + ": vertex " + std::to_string(i) +
                  " has a non-finite (NaN or Inf) coordinate");
}

}  // namespace raycontact
