#include "tactex/exploration/control_core.hpp"

#include <algorithm>
#include <limits>

#include "tactex/exploration/palm_orientation.hpp"
#include "tactex/exploration/velocity_decomposition.hpp"

namespace tactex::exploration {

ControlCore::ControlCore(const ExplorationParams& params, const ObjectEstimate& estimate)
    : params_(params), field_(params.field, estimate, params.contact.normal_radius) {
  params_.Validate();
}

Eigen::Vector3d ControlCore::Gradient(const Eigen::Vector3d& p,
                                      const std::vector<SourceGroup>& groups) const {
  const double eps = params_.field.softening;
  if (params_.velocity.analytic_gradient) return AnalyticGradient(p, groups, eps);
  return WindowGradient(p, groups, eps, params_.velocity.window_n,
                        params_.velocity.window_spacing);
}

double ControlCore::SpeedLimit(double v_max) const {
  return params_.velocity.clamp_speed ? v_max : std::numeric_limits<double>::infinity();
}

void ControlCore::UpdateSources(const ControlInput& in, ControlOutput* out) {
  out->new_contacts.clear();
  out->deleted_attractive = 0;
  AddContacts(in, out);
  for (const FingerInput& f : in.fingers) out->deleted_attractive += field_.DeleteAttractiveNear(f.p_W);
  cloud_.insert(cloud_.end(), out->new_contacts.begin(), out->new_contacts.end());
}

void ControlCore::Update(const ControlInput& in, ControlOutput* out) {
  out->new_contacts.clear();
  out->deleted_attractive = 0;
  AddContacts(in, out);
  // IV.B: an attractive source is explored once a fingertip is within d_min
  for (const FingerInput& f : in.fingers) out->deleted_attractive += field_.DeleteAttractiveNear(f.p_W);
  MaybeRefine(in, out->deleted_attractive);
  const std::vector<SourceGroup> groups =
      in.reconfiguring ? field_.ReconfigurationGroups() : field_.ExplorationGroups();
  FingerVelocities(in, groups, out);
  TcpAndPalm(in, groups, out);
  cloud_.insert(cloud_.end(), out->new_contacts.begin(), out->new_contacts.end());
}

void ControlCore::MaybeRefine(const ControlInput& in, int deleted_attractive) {
  const int after = params_.field.refine_after_stall_steps;
  if (after <= 0 || field_.refined()) return;
  if (deleted_attractive > 0 || last_deletion_step_ < 0) last_deletion_step_ = in.step;
  if (in.reconfiguring || in.step - last_deletion_step_ < after) return;
  std::vector<Eigen::Vector3d> tips;
  tips.reserve(in.fingers.size());
  for (const FingerInput& f : in.fingers) tips.push_back(f.p_W);
  field_.Refine(tips);
  last_deletion_step_ = in.step;  // the next round waits for the next stall
}

void ControlCore::AddContacts(const ControlInput& in, ControlOutput* out) {
  // IV.B: a repulsive source at every pad contact inside the exploration space
  for (const PadContact& c : in.contacts) {
    if (!field_.AddContact(c.p_W)) continue;
    ContactPoint cp;
    cp.p_W = c.p_W;
    cp.pad = c.pad;
    cp.step = in.step;
    out->new_contacts.push_back(cp);
  }
}

void ControlCore::FingerVelocities(const ControlInput& in, const std::vector<SourceGroup>& groups,
                                   ControlOutput* out) {
  const std::size_t n = in.fingers.size();
  out->v_rcp_W.assign(n, Eigen::Vector3d::Zero());
  out->finger_states.assign(n, FingerState::kNonContact);
  out->normals.assign(n, NormalEstimate{});
  const VelocityParams& vp = params_.velocity;
  for (std::size_t i = 0; i < n; ++i) {
    const FingerInput& f = in.fingers[i];
    // eq. (2) on the gradient of the N^3 window around the RCP
    Eigen::Vector3d v = VelocityFromGradient(Gradient(f.p_W, groups), vp.k_v, SpeedLimit(vp.v_max_rcp));
    const PadContact* contact = nullptr;
    for (const PadContact& c : in.contacts)
      if (c.pad == f.pad && !c.is_palm) contact = &c;
    if (contact != nullptr) {
      out->finger_states[i] = FingerState::kContact;
      // IV.D: the normal from the hull of P_r^s, oriented toward the finger
      Eigen::Vector3d hint = f.p_W - contact->p_W;
      if (hint.norm() < 1e-4) hint = contact->p_W - field_.space().X_WB.translation();
      const NormalEstimate est = ContactNormal(f.pad, in.step, contact->p_W, hint);
      out->normals[i] = est;
      // contact state: v projected onto the tangent plane; else the primary v
      if (est.valid && (!in.reconfiguring || params_.contact.project_in_reconfiguration))
        v = ContactStateVelocity(v, est.n_W, params_.contact.press_speed,
                                 params_.contact.keep_speed);
      if (est.valid)
        for (ContactPoint& cp : out->new_contacts)
          if (cp.pad == f.pad) {
            cp.has_normal = true;
            cp.n_W = est.n_W;
          }
    }
    out->v_rcp_W[i] = v;
  }
}

NormalEstimate ControlCore::ContactNormal(int pad, int step, const Eigen::Vector3d& p_c,
                                         const Eigen::Vector3d& hint) {
  auto it = std::find_if(normal_cache_.begin(), normal_cache_.end(),
                         [&](const CachedNormal& c) { return c.pad == pad; });
  if (it == normal_cache_.end()) {
    normal_cache_.push_back(CachedNormal{});
    it = normal_cache_.end() - 1;
    it->pad = pad;
    it->step = -1 - params_.contact.normal_max_age;
  }
  const ContactParams& cp = params_.contact;
  if (step - it->step <= cp.normal_max_age && (p_c - it->p_c).norm() <= cp.normal_reuse_distance)
    return it->est;
  // P_r^s: the cluster centroids within s of the contact, nearest first, capped
  const auto near = field_.repulsive().Within(p_c, cp.normal_radius, cp.max_hull_points);
  it->est = EstimateContactNormal(p_c, near, hint);
  it->step = step;
  it->p_c = p_c;
  return it->est;
}

void ControlCore::TcpAndPalm(const ControlInput& in, const std::vector<SourceGroup>& groups,
                             ControlOutput* out) const {
  const VelocityParams& vp = params_.velocity;
  if (!in.reconfiguring) {
    // IV.C: v_tcp = [V_cs | V_cs_perp] k_c
    std::vector<DecomposedVelocity> parts;
    std::vector<double> weights;
    for (std::size_t i = 0; i < in.fingers.size(); ++i) {
      parts.push_back(Decompose(out->v_rcp_W[i], in.fingers[i].plane_normal_W));
      weights.push_back(vp.finger_weights[static_cast<std::size_t>(in.fingers[i].finger) % 5]);
    }
    out->v_tcp_W = VelocityFromGradient(
        -TcpVelocity(parts, weights, vp.k_cs, vp.k_cs_perp), 1.0, SpeedLimit(vp.v_max_tcp));
    const double n2 = in.palm_n_W.squaredNorm();
    if (params_.palm.yield_in_contact && n2 > 1e-12 &&
        std::any_of(in.contacts.begin(), in.contacts.end(), [](const PadContact& c) { return c.is_palm; })) {
      const double into = out->v_tcp_W.dot(in.palm_n_W) / n2;
      if (into > 0.0) out->v_tcp_W -= into * in.palm_n_W;
    }
  } else {
    // IV.E: TCP in P_r' plus one attractive source at the mean of P_a
    PointSet goal;
    Eigen::Vector3d target = params_.deadlock.tcp_goal_novelty_weighted
                                 ? field_.AttractiveMeanByNovelty(params_.contact.normal_radius)
                                 : field_.AttractiveMean();
    if (params_.deadlock.tcp_goal_around_object) {
      // toward the side of the remaining sources, at the TCP's present
      // distance from the estimated centre
      const Eigen::Vector3d o = field_.space().X_WB.translation();
      const Eigen::Vector3d d = target - o;
      const double r = (in.p_tcp_W - o).norm();
      target = d.norm() > 1e-3 ? Eigen::Vector3d(o + r * d.normalized()) : in.p_tcp_W;
    }
    goal.Push(target, 1.0);
    std::vector<SourceGroup> g = groups;
    g.push_back({&goal, AttractiveCoefficient(params_.field.C_a, 1.0)});
    out->v_tcp_W = VelocityFromGradient(Gradient(in.p_tcp_W, g), vp.k_v, SpeedLimit(vp.v_max_tcp));
  }
  // IV.F: palm normal toward the centre of mass of P_a within d_m of the TCP
  out->has_palm_target = PalmTarget(field_, in.p_tcp_W, params_.palm, &out->palm_target_W);
}

}  // namespace tactex::exploration
