#pragma once

#include "tactex/hal/object_spec.hpp"
#include "tactex/exploration/types.hpp"

namespace tactex::exploration {

/// Noise added to a scene-derived estimate (simulation, paper V).
struct EstimateNoise {
  double position = 0.0;     ///< std dev per axis [m]
  double orientation = 0.0;  ///< std dev of the rotation angle [rad]
  double size = 0.0;         ///< relative std dev of each extent [-]
  unsigned seed = 1;
  void Validate() const;
};

/// The estimate a camera would give, taken from the scene: centre and
/// orientation of the object frame, full extents of its box. Throws
/// std::invalid_argument for meshes (extents unknown until loaded).
ObjectEstimate EstimateFromObject(const hal::ObjectSpec& object, const EstimateNoise& noise = {});

/// The estimate of a mesh object as a camera that knows the mesh would give
/// it: the bounding box of its vertices (times mesh_scale) in the object
/// frame, placed by X_WO. Reads the vertices ("v x y z" lines) of an OBJ
/// file; throws std::invalid_argument naming the mesh path if the file cannot
/// be read or has no vertex. Used by the CLI and the tuning tool alike, so both
/// explore a mesh from the same field.
ObjectEstimate EstimateFromMeshFile(const hal::ObjectSpec& object);

}  // namespace tactex::exploration
