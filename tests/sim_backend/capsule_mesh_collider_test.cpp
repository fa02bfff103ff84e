#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <ode/ode.h>

#include "capsule_mesh_collider.hpp"
#include "object_model.hpp"
#include "ode_context.hpp"
#include "ode_trimesh.hpp"
#include "sim_test_util.hpp"

namespace tactex::sim {
namespace {

using Eigen::Vector3d;

// a flat square [-h, h]^2 at z = 0, n x n cells of two triangles each, facing +z
TriangleMesh Floor(double h, int n) {
  TriangleMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.vertices.emplace_back(-h + 2 * h * i / n, -h + 2 * h * j / n, 0.0);
  auto id = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

// a roof: two slopes meeting in a ridge along y at z = 0, falling off in x
TriangleMesh Roof(double slope) {
  TriangleMesh m;
  m.vertices = {{-0.05, -0.05, -0.05 * slope}, {0, -0.05, 0}, {0.05, -0.05, -0.05 * slope},
                {-0.05, 0.05, -0.05 * slope},  {0, 0.05, 0},  {0.05, 0.05, -0.05 * slope}};
  m.triangles = {{0, 1, 4}, {0, 4, 3}, {1, 2, 5}, {1, 5, 4}};
  return m;
}

constexpr double kR = 0.0085, kL = 0.033;

TEST(CapsuleMeshCollider, ACapsuleLyingOnAFloorIsHeldAtBothEndsWithItsPenetration) {
  const CapsuleMeshCollider c(Floor(0.05, 12));
  MeshContact out[3];
  const double h = kR - 0.001;  // 1 mm in
  const int n = c.Collide({-kL / 2, 0.003, h}, {kL / 2, 0.003, h}, kR, 3, 0.001, out);
  ASSERT_GE(n, 2);
  double x_min = 1, x_max = -1;
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(out[i].depth, 0.001, 1e-12);
    EXPECT_NEAR(out[i].n.z(), 1.0, 1e-12);
    EXPECT_NEAR(out[i].p.z(), 0.0, 1e-12);  // on the surface
    EXPECT_NEAR(out[i].p.y(), 0.003, 1e-12);  // under the axis
    x_min = std::min(x_min, out[i].p.x());
    x_max = std::max(x_max, out[i].p.x());
  }
  EXPECT_GT(x_max - x_min, 0.6 * kL);  // spread along the capsule, not all at one place
}

TEST(CapsuleMeshCollider, ZeroAreaTrianglesAreLeftOutAndAMeshOfOnlyThoseIsRefused) {
  TriangleMesh m = Floor(0.05, 2);  // 8 triangles
  m.vertices.push_back(m.vertices[2]);  // (0.05, -0.05, 0): v0, v1 and it lie on one line
  m.triangles.push_back({0, 1, static_cast<int>(m.vertices.size()) - 1});
  EXPECT_EQ(CapsuleMeshCollider(m).num_triangles(), 8);
  TriangleMesh flat;
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.triangles = {{0, 1, 2}};
  EXPECT_THROW(CapsuleMeshCollider{flat}, std::invalid_argument);
  EXPECT_THROW(CapsuleMeshCollider{TriangleMesh{}}, std::invalid_argument);
}

TEST(CapsuleMeshCollider, NothingAboveTheRadiusOrBeyondTheMesh) {
  const CapsuleMeshCollider c(Floor(0.05, 12));
  MeshContact out[3];
  EXPECT_EQ(c.Collide({-kL / 2, 0, kR + 1e-4}, {kL / 2, 0, kR + 1e-4}, kR, 3, 0.001, out), 0);
  EXPECT_EQ(c.Collide({0.07, 0, 0.0}, {0.09, 0, 0.0}, kR, 3, 0.001, out), 0);  // beside the square
}

TEST(CapsuleMeshCollider, ATiltedCapsuleTouchesWithItsLowerEnd) {
  const CapsuleMeshCollider c(Floor(0.05, 12));
  MeshContact out[3];
  const Vector3d a(0.0, 0.0, kR - 0.002), b(0.03, 0.0, 0.02);  // a 2 mm deep, b far above
  const int n = c.Collide(a, b, kR, 3, 0.001, out);
  ASSERT_EQ(n, 1);
  EXPECT_NEAR(out[0].depth, 0.002, 1e-12);
  EXPECT_NEAR(out[0].n.z(), 1.0, 1e-12);
  EXPECT_NEAR(out[0].p.x(), 0.0, 1e-12);
}

TEST(CapsuleMeshCollider, AnAxisThroughTheSurfaceIsPushedOutAlongTheFaceNormal) {
  const CapsuleMeshCollider c(Floor(0.05, 12));
  MeshContact out[3];
  // one end 3 mm below the floor, the other above: the deepest contact lifts it
  const int n = c.Collide({0.0, 0.0, -0.003}, {0.03, 0.0, 0.004}, kR, 3, 0.001, out);
  ASSERT_GE(n, 1);
  EXPECT_NEAR(out[0].n.z(), 1.0, 1e-12);
  EXPECT_NEAR(out[0].depth, kR + 0.003, 1e-9);
  // an axis wholly behind the face, within the radius, is pushed out too (one-sided)
  ASSERT_GE(c.Collide({-0.01, 0.0, -0.002}, {0.01, 0.0, -0.002}, kR, 3, 0.001, out), 1);
  EXPECT_NEAR(out[0].n.z(), 1.0, 1e-12);
  EXPECT_NEAR(out[0].depth, kR + 0.002, 1e-9);
}

TEST(CapsuleMeshCollider, OnARidgeTheNormalIsTheDirectionFromTheRidgeToTheAxis) {
  const CapsuleMeshCollider c(Roof(0.5));
  MeshContact out[3];
  // the axis along the ridge, 5 mm above it and 2 mm to the side
  const int n = c.Collide({0.002, -0.015, 0.005}, {0.002, 0.015, 0.005}, kR, 3, 0.001, out);
  ASSERT_GE(n, 1);
  const Vector3d expected = Vector3d(0.002, 0, 0.005).normalized();
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(out[i].n.dot(expected), 1.0, 1e-9);
    EXPECT_NEAR(out[i].depth, kR - std::hypot(0.002, 0.005), 1e-9);
    EXPECT_NEAR(out[i].p.x(), 0.0, 1e-12);
    EXPECT_NEAR(out[i].p.z(), 0.0, 1e-12);
  }
}

// The world asks MayTouch before it calls ODE's collider: it must never say
// no where there is a contact, and it should say no well away from the mesh.
TEST(CapsuleMeshCollider, MayTouchIsFalseOnlyWhereNothingIsWithinTheRadius) {
  hal::ObjectSpec o;
  o.kind = hal::ObjectSpec::Kind::kMesh;
  o.mesh_path = test::SourcePath("models/objects/telephone_receiver.obj");
  const ObjectModel object(o);
  const CapsuleMeshCollider c(object.mesh());
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> off(0.0, 3.0 * kR);
  int touching = 0, far_said_no = 0, far = 0;
  for (const Vector3d& p : object.SampleSurface(1000, 9)) {
    const Vector3d w(g(rng), g(rng), g(rng)), axis(g(rng), g(rng), g(rng));
    const Vector3d centre = p + off(rng) * w.normalized();
    const Vector3d a = centre - 0.5 * kL * axis.normalized(), b = centre + 0.5 * kL * axis.normalized();
    MeshContact out[3];
    const bool may = c.MayTouch(a, b, kR);
    if (c.Collide(a, b, kR, 3, 0.0, out) > 0) {
      ++touching;
      EXPECT_TRUE(may);
    }
    // the same capsule 3 radii farther out along a random direction
    const Vector3d shift = 3.0 * kR * Vector3d(g(rng), g(rng), g(rng)).normalized();
    double nearest = 1e9;
    for (double s = 0.0; s <= 1.0; s += 0.05) nearest = std::min(nearest, object.DistanceToSurface(a + shift + s * (b - a)));
    if (nearest > kR + 0.002) {
      ++far;
      far_said_no += !c.MayTouch(a + shift, b + shift, kR);
    }
  }
  EXPECT_GT(touching, 500);
  ASSERT_GT(far, 50);
  EXPECT_GT(far_said_no, 0.9 * far) << far_said_no << " of " << far;
}

// Against ODE's capsule-trimesh collider (all contacts, not the first ones)
// on the telephone receiver, a link resting on or near its surface: the same
// poses touch, and the deepest penetrations mostly agree.
TEST(CapsuleMeshCollider, AgreesWithOdesColliderOnTheReceiver) {
  hal::ObjectSpec o;
  o.kind = hal::ObjectSpec::Kind::kMesh;
  o.mesh_path = test::SourcePath("models/objects/telephone_receiver.obj");
  const ObjectModel object(o);
  const TriangleMesh& m = object.mesh();
  const CapsuleMeshCollider mine(m);

  OdeContext ode;
  OdeContext::PrepareThread();
  const OdeTriMeshData data(m);
  dGeomID mesh = dCreateTriMesh(nullptr, data.id(), nullptr, nullptr, nullptr);
  dGeomID cap = dCreateCapsule(nullptr, kR, kL);

  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> height(0.3 * kR, 1.3 * kR), tilt(-0.4, 0.4);
  int both = 0, only_mine = 0, only_ode = 0, close_depth = 0, ode_deeper = 0;
  const auto samples = object.SampleSurface(1500, 5);
  for (const Vector3d& p : samples) {
    // the face normal of the nearest triangle
    Vector3d n = Vector3d::UnitZ();
    double best = 1e9;
    for (const auto& t : m.triangles) {
      const double d = PointTriangleDistance(p, m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]);
      if (d < best) best = d, n = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).normalized();
    }
    const Vector3d w(g(rng), g(rng), g(rng));
    const Vector3d axis = ((w - w.dot(n) * n).normalized() + std::tan(tilt(rng)) * n).normalized();
    const Vector3d centre = p + height(rng) * n;
    const Vector3d a = centre - 0.5 * kL * axis, b = centre + 0.5 * kL * axis;
    MeshContact out[3];
    const int n_mine = mine.Collide(a, b, kR, 3, 0.0, out);
    double d_mine = 0.0;
    for (int i = 0; i < n_mine; ++i) d_mine = std::max(d_mine, out[i].depth);
    dMatrix3 R;
    dRFromZAxis(R, axis.x(), axis.y(), axis.z());
    dGeomSetPosition(cap, centre.x(), centre.y(), centre.z());
    dGeomSetRotation(cap, R);
    dContactGeom oc[64];
    const int n_ode = dCollide(cap, mesh, 64, oc, sizeof(dContactGeom));
    double d_ode = 0.0;
    for (int i = 0; i < n_ode; ++i) d_ode = std::max(d_ode, static_cast<double>(oc[i].depth));
    if (n_mine > 0 && n_ode > 0) {
      ++both;
      close_depth += std::abs(d_mine - d_ode) < 0.0005;
      ode_deeper += d_ode > d_mine + 0.0005;
    } else if (n_mine > 0) {
      ++only_mine;
    } else if (n_ode > 0) {
      ++only_ode;
    }
  }
  dGeomDestroy(cap);
  dGeomDestroy(mesh);
  // measured: 1318 touch in both, 7 in this one only (grazing, ODE's
  // tolerance), 0 in ODE's only; 1134 deepest depths within 0.5 mm. ODE
  // judges each triangle alone and may push a capsule off a triangle's edge
  // sideways by less than its true penetration, never deeper than it.
  EXPECT_GT(both, 1200);
  EXPECT_LE(only_mine + only_ode, 15);
  EXPECT_GT(close_depth, 0.8 * both);
  EXPECT_LE(ode_deeper, 0.01 * both) << ode_deeper;
}

}  // namespace
}  // namespace tactex::sim
