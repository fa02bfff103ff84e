#include "capsule_mesh_collider.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

namespace tactex::sim {
namespace {

using Eigen::Vector3d;

constexpr int kLeafSize = 2;
constexpr int kMaxCandidates = 256;
constexpr int kMaxBins = 3;
constexpr int kStackDepth = 64;

double Clamp01(double v) { return std::min(std::max(v, 0.0), 1.0); }

// Closest points of the segments p1-q1 and p2-q2; returns their squared
// distance (clamped parametric form, Ericson 5.1.9).
double SegmentSegment(const Vector3d& p1, const Vector3d& q1, const Vector3d& p2, const Vector3d& q2,
                      Vector3d* c1, Vector3d* c2) {
  const Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kTiny = 1e-24;
  double s = 0.0, t = 0.0;
  if (a <= kTiny && e <= kTiny) {
    // both degenerate to points: s = t = 0
  } else if (a <= kTiny) {
    t = Clamp01(f / e);
  } else {
    const double c = d1.dot(r);
    if (e <= kTiny) {
      s = Clamp01(-c / a);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 1e-12 * a * e ? Clamp01((b * f - c * e) / denom) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = Clamp01(-c / a);
      } else if (t > 1.0) {
        t = 1.0;
        s = Clamp01((b - c) / a);
      }
    }
  }
  *c1 = p1 + s * d1;
  *c2 = p2 + t * d2;
  return (*c1 - *c2).squaredNorm();
}

// The segment a + s d, s in [0, 1], meets the box [lo, hi] (slab test;
// inv_d holds 1 / d per axis, +-1e300 for a zero component, so that no
// product is NaN and an axis-parallel segment outside a slab is rejected).
bool SegmentMeetsBox(const Vector3d& a, const Vector3d& inv_d, const Vector3d& lo, const Vector3d& hi) {
  const Eigen::Array3d ta = (lo - a).array() * inv_d.array(), tb = (hi - a).array() * inv_d.array();
  const double t0 = std::max(0.0, ta.min(tb).maxCoeff()), t1 = std::min(1.0, ta.max(tb).minCoeff());
  return t0 <= t1;
}

// squared distance from p to the segment a + s d, s in [0, 1]; dd = d.d
double PointSegment2(const Vector3d& p, const Vector3d& a, const Vector3d& d, double dd) {
  const Vector3d w = p - a;
  const double s = dd > 0.0 ? Clamp01(w.dot(d) / dd) : 0.0;
  return (w - s * d).squaredNorm();
}

// narrows [lo, hi] to the s with A + B s >= 0
void Clip(double A, double B, double* lo, double* hi) {
  if (B > 0.0) *lo = std::max(*lo, -A / B);
  else if (B < 0.0) *hi = std::min(*hi, -A / B);
  else if (A < 0.0) *hi = -1.0;
}

}  // namespace

CapsuleMeshCollider::CapsuleMeshCollider(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) throw std::invalid_argument("CapsuleMeshCollider: the mesh has no triangles");
  std::vector<Tri> all;
  all.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    Tri k;
    k.v0 = mesh.vertices[t[0]];
    k.v1 = mesh.vertices[t[1]];
    k.v2 = mesh.vertices[t[2]];
    const Vector3d n = (k.v1 - k.v0).cross(k.v2 - k.v0);
    if (!(n.norm() > 0.0)) continue;  // zero area: no surface to touch
    k.n = n.normalized();
    k.centre = (k.v0 + k.v1 + k.v2) / 3.0;
    const Vector3d* v[3] = {&k.v0, &k.v1, &k.v2};
    for (int e = 0; e < 3; ++e) {
      k.m[e] = k.n.cross(*v[(e + 1) % 3] - *v[e]).normalized();  // in the plane, toward the inside
      k.mo[e] = k.m[e].dot(*v[e]);
    }
    k.radius = std::sqrt(std::max({(k.v0 - k.centre).squaredNorm(), (k.v1 - k.centre).squaredNorm(),
                                   (k.v2 - k.centre).squaredNorm()}));
    all.push_back(k);
  }
  if (all.empty()) throw std::invalid_argument("CapsuleMeshCollider: every triangle of the mesh has zero area");
  std::vector<int> order(all.size());
  for (size_t i = 0; i < all.size(); ++i) order[i] = static_cast<int>(i);
  nodes_.reserve(2 * all.size() / kLeafSize + 2);
  Build(all, order, 0, static_cast<int>(order.size()));
  tris_.reserve(all.size());
  for (int i : order) tris_.push_back(all[i]);
}

int CapsuleMeshCollider::Build(const std::vector<Tri>& all, std::vector<int>& order, int begin, int end) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Vector3d lo = Vector3d::Constant(INFINITY), hi = Vector3d::Constant(-INFINITY);
  Vector3d clo = lo, chi = hi;  // the centres' bounds choose the split
  for (int i = begin; i < end; ++i) {
    const Tri& k = all[order[i]];
    lo = lo.cwiseMin(k.v0).cwiseMin(k.v1).cwiseMin(k.v2);
    hi = hi.cwiseMax(k.v0).cwiseMax(k.v1).cwiseMax(k.v2);
    clo = clo.cwiseMin(k.centre);
    chi = chi.cwiseMax(k.centre);
  }
  nodes_[index].lo = lo;
  nodes_[index].hi = hi;
  if (end - begin <= kLeafSize) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  int axis = 0;
  (chi - clo).maxCoeff(&axis);
  const int mid = (begin + end) / 2;
  std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                   [&](int x, int y) { return all[x].centre[axis] < all[y].centre[axis]; });
  Build(all, order, begin, mid);
  const int right = Build(all, order, mid, end);
  nodes_[index].first = right;
  return index;
}

void CapsuleMeshCollider::Closest(const Tri& k, const Vector3d& a, const Vector3d& b, double da, double db,
                                  Candidate* c) const {
  const bool crossing = (da > 0.0) != (db > 0.0) && da != db;
  if (crossing) {
    // inside the triangle the axis touches it
    const Vector3d x = a + (da / (da - db)) * (b - a);
    if (k.Inside(x)) {
      c->t = c->q = x;
      c->d2 = 0.0;
      return;
    }
  }
  // Otherwise the closest pair has an end of the axis over the triangle's
  // inside, or an edge of the triangle, in it. Without a crossing, the end
  // nearer the plane is closest when it lies over the inside.
  const bool a_nearer = std::abs(da) <= std::abs(db);
  const Vector3d& pn = a_nearer ? a : b;
  const Vector3d& pf = a_nearer ? b : a;
  const double dn = a_nearer ? da : db, df = a_nearer ? db : da;
  c->d2 = INFINITY;
  const Vector3d tn = pn - dn * k.n;
  if (k.Inside(tn)) {
    c->q = pn;
    c->t = tn;
    c->d2 = dn * dn;
    if (!crossing) return;
  }
  const Vector3d tf = pf - df * k.n;
  if (df * df < c->d2 && k.Inside(tf)) {
    c->q = pf;
    c->t = tf;
    c->d2 = df * df;
  }
  const Vector3d* v[3] = {&k.v0, &k.v1, &k.v2};
  for (int e = 0; e < 3; ++e) {
    Vector3d q, t;
    const double d2 = SegmentSegment(a, b, *v[e], *v[(e + 1) % 3], &q, &t);
    if (d2 < c->d2) {
      c->q = q;
      c->t = t;
      c->d2 = d2;
    }
  }
}

bool CapsuleMeshCollider::Behind(const Tri& k, const Vector3d& a, const Vector3d& d, double da, double db,
                                 double r, Candidate* c) const {
  // the part of the axis behind the plane (f(s) = da + s (db - da) <= 0),
  // by at most r, whose foot lies over the triangle (within 1 nm of it)
  double lo = 0.0, hi = 1.0;
  Clip(-da, -(db - da), &lo, &hi);
  // no deeper than the radius: an axis farther behind is nearer the other
  // side of a thin part than this face
  Clip(da + r, db - da, &lo, &hi);
  for (int e = 0; e < 3 && lo <= hi; ++e) Clip(k.m[e].dot(a) - k.mo[e] + 1e-9, k.m[e].dot(d), &lo, &hi);
  if (lo > hi) return false;
  const double f_lo = da + lo * (db - da), f_hi = da + hi * (db - da);
  const double s = f_lo <= f_hi ? lo : hi, f = std::min(f_lo, f_hi);
  c->q = a + s * d;
  c->t = c->q - f * k.n;
  c->d2 = f * f;
  c->gap = std::min(f, 0.0);
  return true;
}

MeshContact CapsuleMeshCollider::ToContact(const Candidate& c, double r) const {
  MeshContact m;
  m.p = c.t;
  m.depth = r - c.gap;
  // in front: from the triangle's closest point to the axis; behind: the face normal
  m.n = c.gap > 0.0 ? Vector3d((c.q - c.t) / c.gap) : tris_[c.tri].n;
  return m;
}

template <class Visit>
void CapsuleMeshCollider::ForEachNear(const Vector3d& a, const Vector3d& b, double r, Visit&& visit) const {
  const Vector3d qlo = a.cwiseMin(b).array() - r, qhi = a.cwiseMax(b).array() + r;
  const Vector3d d = b - a;
  const double dd = d.squaredNorm();
  Vector3d inv_d;
  for (int k = 0; k < 3; ++k) inv_d[k] = d[k] != 0.0 ? 1.0 / d[k] : 1e300;
  int stack[kStackDepth];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if ((node.lo.array() > qhi.array()).any() || (node.hi.array() < qlo.array()).any()) continue;
    // the axis must meet the box grown by the radius (the capsule's box is
    // loose for an axis across the frame's axes)
    if (!SegmentMeetsBox(a, inv_d, node.lo.array() - r, node.hi.array() + r)) continue;
    if (node.count == 0) {
      if (top + 2 > kStackDepth) continue;  // deeper than any balanced tree of 2^60 triangles
      stack[top++] = node.first;
      stack[top++] = static_cast<int>(&node - nodes_.data()) + 1;
      continue;
    }
    for (int i = node.first; i < node.first + node.count; ++i) {
      const Tri& k = tris_[i];
      const double reach = k.radius + r;
      const double ps2 = PointSegment2(k.centre, a, d, dd);
      if (ps2 > reach * reach) continue;
      Near nr;
      nr.tri = i;
      nr.da = k.n.dot(a - k.v0);
      nr.db = k.n.dot(b - k.v0);
      // the axis point closest to any point of the triangle is its
      // projection, clamped: within the triangle's own stretch of the axis,
      // where the plane bounds the distance from below
      double s0 = 0.0, s1 = 0.0;
      if (dd > 0.0) {
        const double p0 = (k.v0 - a).dot(d), p1 = (k.v1 - a).dot(d), p2 = (k.v2 - a).dot(d);
        s0 = Clamp01(std::min({p0, p1, p2}) / dd);
        s1 = Clamp01(std::max({p0, p1, p2}) / dd);
        nr.s_centre = Clamp01((p0 + p1 + p2) / (3.0 * dd));
      }
      const double f0 = nr.da + s0 * (nr.db - nr.da), f1 = nr.da + s1 * (nr.db - nr.da);  // plane distance there
      const double plane_lb = (f0 > 0.0) != (f1 > 0.0) ? 0.0 : std::min(std::abs(f0), std::abs(f1));
      // in the plane: how far the axis' shadow stays outside an edge's line
      double side_lb = 0.0;
      for (int e = 0; e < 3; ++e) {
        const double g0 = k.m[e].dot(a) - k.mo[e], gd = k.m[e].dot(d);
        side_lb = std::max(side_lb, -std::max(g0 + s0 * gd, g0 + s1 * gd));
      }
      // |axis point - triangle point|^2 = (plane distance)^2 + (in-plane distance)^2
      nr.lb = std::max(std::sqrt(plane_lb * plane_lb + side_lb * side_lb), std::sqrt(ps2) - k.radius);
      if (nr.lb >= r) continue;
      nr.f_min = std::min(f0, f1);
      if (!visit(nr)) return;
    }
  }
}

bool CapsuleMeshCollider::MayTouch(const Vector3d& a, const Vector3d& b, double r) const {
  bool near = false;
  ForEachNear(a, b, r, [&](const Near&) { return !(near = true); });
  return near;
}

int CapsuleMeshCollider::Collide(const Vector3d& a, const Vector3d& b, double r, int max_contacts, double merge_m,
                                 MeshContact* out) const {
  if (max_contacts <= 0 || !(r > 0.0)) return 0;
  const int bins = std::min(max_contacts, kMaxBins);
  const Vector3d d = b - a;
  auto bin_of = [bins](double s) { return std::min(bins - 1, static_cast<int>(s * bins)); };
  // 1. the triangles that may lie within r, each with a lower bound of its
  //    gap, negative when the axis may lie behind its plane
  Pending pend[kMaxCandidates];
  int np = 0;
  ForEachNear(a, b, r, [&](const Near& nr) {
    const double lb = nr.f_min < 0.0 ? nr.f_min : nr.lb;
    if (np == kMaxCandidates) {
      // full (a capsule on a very fine mesh): drop the farthest bound
      int worst = 0;
      for (int j = 1; j < np; ++j)
        if (pend[j].lb > pend[worst].lb) worst = j;
      if (lb >= pend[worst].lb) return true;
      pend[worst] = pend[--np];
    }
    pend[np++] = Pending{nr, lb, bin_of(nr.s_centre)};
    return true;
  });
  if (np == 0) return 0;
  // 2. exact distances in the order of the bounds, the deepest contact of
  //    each stretch of the axis (by the triangle centre's place along it)
  //    kept; a triangle whose bound can not beat its stretch's is skipped
  for (int i = 1; i < np; ++i) {  // few: insertion sort
    const Pending p = pend[i];
    int j = i;
    for (; j > 0 && pend[j - 1].lb > p.lb; --j) pend[j] = pend[j - 1];
    pend[j] = p;
  }
  Candidate best[kMaxBins];
  for (int k = 0; k < bins; ++k) best[k].gap = r, best[k].tri = -1;
  for (int j = 0; j < np; ++j) {
    const Pending& p = pend[j];
    Candidate& slot = best[p.bin];
    if (p.lb >= slot.gap) continue;
    const Tri& k = tris_[p.near.tri];
    Candidate c;
    if (!(p.near.f_min < 0.0 && Behind(k, a, d, p.near.da, p.near.db, r, &c))) {
      Closest(k, a, b, p.near.da, p.near.db, &c);
      // in front of the face where closest; behind it but not over it: the
      // neighbour the axis is behind gives the contact
      if (!(c.d2 > 0.0 && (c.q - c.t).dot(k.n) >= 0.0)) continue;
      c.gap = std::sqrt(c.d2);
    }
    if (c.gap >= slot.gap) continue;
    c.tri = p.near.tri;
    slot = c;
  }
  // 3. one contact per stretch, those within merge_m of a deeper one dropped
  int order[kMaxBins], nb = 0;
  for (int k = 0; k < bins; ++k)
    if (best[k].tri >= 0) order[nb++] = k;
  for (int i = 1; i < nb; ++i)  // deepest first
    for (int j = i; j > 0 && best[order[j]].gap < best[order[j - 1]].gap; --j) std::swap(order[j], order[j - 1]);
  int n = 0;
  for (int i = 0; i < nb; ++i) {
    const Candidate& c = best[order[i]];
    bool dup = false;
    for (int j = 0; j < i && !dup; ++j) dup = (best[order[j]].t - c.t).squaredNorm() < merge_m * merge_m;
    if (!dup) out[n++] = ToContact(c, r);
  }
  return n;
}

}  // namespace tactex::sim
