#pragma once

#include <vector>

#include <Eigen/Core>

#include "triangle_mesh.hpp"

namespace tactex::sim {

/// One contact of a capsule with a mesh, in the mesh's frame.
struct MeshContact {
  Eigen::Vector3d p;   ///< on the mesh: the triangle's point closest to the capsule's axis [m]
  Eigen::Vector3d n;   ///< unit, from the mesh toward the capsule (moving the capsule along n separates)
  double depth = 0.0;  ///< penetration: the radius minus the axis' distance to the mesh [m], > 0
};

/// Contacts of capsules (sphere-swept segments) with one fixed triangle mesh.
///
/// Replaces ODE's capsule-trimesh collider, whose OBB walk of OPCODE's tree
/// and per-triangle separating-axis tests were a quarter of a receiver
/// episode's physics: here an AABB tree over the triangles is walked with the
/// capsule's box, and the triangles a bounding sphere and a plane bound can
/// not reject become candidates. The axis is cut into as many stretches as
/// contacts are wanted (at most three), and each candidate belongs to the
/// stretch its centre lies along; in bound order, a candidate gets its exact
/// closest point to the axis only while its bound can still beat the deepest
/// contact found so far in its stretch. Each stretch gives its deepest
/// contact, so a capsule lying on a surface is held along its length. The normal is the direction from the triangle's closest point to the
/// axis: the true normal of the distance between the two, at edges and
/// vertices too. Contacts are one-sided: an axis behind a triangle's plane
/// over its inside is pushed out along the face normal, by the radius plus
/// the depth of its deepest point there (up to a radius); a triangle an axis
/// is behind, but not over, gives nothing (a neighbour does).
///
/// Immutable after construction; Collide is const and allocation-free, so
/// one collider may serve any number of threads.
class CapsuleMeshCollider {
 public:
  /// Builds the tree. Throws std::invalid_argument for a mesh without a
  /// triangle of non-zero area.
  explicit CapsuleMeshCollider(const TriangleMesh& mesh);

  /// Contacts of the capsule with axis a-b (mesh frame) and radius r > 0.
  /// Writes at most min(max_contacts, 3) contacts to `out` and returns their
  /// number; candidates closer than merge_m to a kept contact are not kept.
  int Collide(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, int max_contacts, double merge_m,
              MeshContact* out) const;

  /// Whether some triangle may lie within r of the axis a-b (a conservative
  /// bound, no contacts computed): false means the capsule touches nothing.
  bool MayTouch(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) const;

  /// Triangles in the tree (those of zero area are left out).
  int num_triangles() const { return static_cast<int>(tris_.size()); }

 private:
  struct Tri {
    Eigen::Vector3d v0, v1, v2;
    Eigen::Vector3d n;  ///< unit face normal, by the winding (v1 - v0) x (v2 - v0)
    Eigen::Vector3d centre;  ///< of a sphere around the triangle
    double radius = 0.0;
    Eigen::Vector3d m[3];  ///< in-plane normals of the edges v0v1, v1v2, v2v0, toward the inside
    double mo[3];          ///< m[e] . (the edge's first vertex)
    /// x on the plane lies inside the triangle, or within `tol` [m] outside an edge
    bool Inside(const Eigen::Vector3d& x, double tol = 0.0) const {
      return m[0].dot(x) >= mo[0] - tol && m[1].dot(x) >= mo[1] - tol && m[2].dot(x) >= mo[2] - tol;
    }
  };
  struct Node {
    Eigen::Vector3d lo, hi;
    int first = 0;  ///< leaf: first triangle; inner: right child (the left one follows the node)
    int count = 0;  ///< leaf: number of triangles; inner: 0
  };
  struct Candidate {
    Eigen::Vector3d t, q;  ///< closest points on the triangle and on the axis
    double d2;             ///< their squared distance
    double gap;            ///< the axis' distance in front of the triangle, negative behind it
    int tri;
  };

  int Build(const std::vector<Tri>& all, std::vector<int>& order, int begin, int end);
  struct Near {
    double lb;        ///< lower bound of the triangle's distance to the axis, < r
    double da, db;    ///< signed distances of the axis' ends to its plane
    double f_min;     ///< the lowest signed plane distance along the triangle's stretch of the axis
    double s_centre = 0.0;  ///< where its centre lies along the axis, [0, 1]
    int tri;
  };
  /// Calls visit(const Near&) for each triangle whose bounds leave it within
  /// r of the axis, until visit returns false.
  template <class Visit>
  void ForEachNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, Visit&& visit) const;

  struct Pending {
    Near near;
    double lb;  ///< lower bound of the candidate's gap (negative: it may lie behind the plane)
    int bin;    ///< the stretch of the axis its centre lies along
  };

  /// Closest points of the axis a-b and triangle k (da, db: the ends'
  /// signed distances to its plane).
  void Closest(const Tri& k, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double da, double db,
               Candidate* c) const;
  /// The deepest point of the axis a + s d behind triangle k's plane (by at
  /// most r) over its inside, as a candidate of negative gap; false when no
  /// part is.
  bool Behind(const Tri& k, const Eigen::Vector3d& a, const Eigen::Vector3d& d, double da, double db, double r,
              Candidate* c) const;
  MeshContact ToContact(const Candidate& c, double r) const;

  std::vector<Tri> tris_;  ///< in the tree's leaf order
  std::vector<Node> nodes_;
};

}  // namespace tactex::sim
