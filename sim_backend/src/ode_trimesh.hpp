#pragma once

#include <vector>

#include <ode/ode.h>

#include "triangle_mesh.hpp"

namespace tactex::sim {

/// ODE's triangle-mesh data of a TriangleMesh, with the vertex and index
/// arrays it points into (ODE keeps pointers, not copies). Destroy every
/// trimesh geom made from it first.
class OdeTriMeshData {
 public:
  explicit OdeTriMeshData(const TriangleMesh& m) {
    for (const auto& v : m.vertices) vertices_.insert(vertices_.end(), {v.x(), v.y(), v.z()});
    for (const auto& t : m.triangles)
      for (int i : t) indices_.push_back(static_cast<dTriIndex>(i));
    data_ = dGeomTriMeshDataCreate();
    dGeomTriMeshDataBuildDouble(data_, vertices_.data(), 3 * sizeof(double), static_cast<int>(m.vertices.size()),
                                indices_.data(), static_cast<int>(indices_.size()), 3 * sizeof(dTriIndex));
  }
  ~OdeTriMeshData() { dGeomTriMeshDataDestroy(data_); }
  OdeTriMeshData(const OdeTriMeshData&) = delete;
  OdeTriMeshData& operator=(const OdeTriMeshData&) = delete;

  dTriMeshDataID id() const { return data_; }

 private:
  std::vector<double> vertices_;
  std::vector<dTriIndex> indices_;
  dTriMeshDataID data_ = nullptr;
};

}  // namespace tactex::sim
