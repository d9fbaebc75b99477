#pragma once

namespace raycontact {

/// How a mesh file is turned into a TriangleMesh.
struct ReadOptions {
  /// Length-unit scale applied on load: 1 for files in metres, 1e-3 for files in millimetres.
  double scale = 1.0;
  /// Keep non-finite coordinates instead of throwing (only for diagnostics: mesh-info).
  bool allow_non_finite = false;
};

}  // namespace raycontact
