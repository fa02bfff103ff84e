#include "urdf_parser.hpp"

#include <cmath>
#include <deque>
#include <map>
#include <sstream>
#include <stdexcept>

#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>

namespace tactex::hal {
namespace {

using tinyxml2::XMLElement;

[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument("URDF " + where + ": " + what);
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  X.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return X;
}

Eigen::Vector3d ParseVec3(const char* text, const std::string& where) {
  if (!text) Fail(where, "missing 3-vector attribute");
  std::istringstream ss(text);
  Eigen::Vector3d v;
  if (!(ss >> v.x() >> v.y() >> v.z())) Fail(where, std::string("'") + text + "' is not 3 numbers");
  if (!v.allFinite()) Fail(where, std::string("'") + text + "' is not finite");
  return v;
}

Eigen::Isometry3d ParseOrigin(const XMLElement* parent, const std::string& where) {
  const XMLElement* o = parent->FirstChildElement("origin");
  if (!o) return Eigen::Isometry3d::Identity();
  const Eigen::Vector3d xyz = o->Attribute("xyz") ? ParseVec3(o->Attribute("xyz"), where + "/origin xyz")
                                                  : Eigen::Vector3d::Zero();
  const Eigen::Vector3d rpy = o->Attribute("rpy") ? ParseVec3(o->Attribute("rpy"), where + "/origin rpy")
                                                  : Eigen::Vector3d::Zero();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX())).toRotationMatrix();
  X.translation() = xyz;
  return X;
}

double PositiveAttr(const XMLElement* e, const char* name, const std::string& where) {
  double v = 0.0;
  if (e->QueryDoubleAttribute(name, &v) != tinyxml2::XML_SUCCESS) Fail(where, std::string("missing attribute ") + name);
  if (!std::isfinite(v) || v <= 0.0) Fail(where, std::string(name) + " must be a finite positive number");
  return v;
}

Shape ParsePadGeometry(const XMLElement* pad, const std::string& where) {
  const XMLElement* g = pad->FirstChildElement("geometry");
  if (!g || !g->FirstChildElement()) Fail(where, "missing <geometry>");
  const XMLElement* s = g->FirstChildElement();
  Shape shape;
  const std::string kind = s->Name();
  if (kind == "sphere") {
    shape.kind = Shape::Kind::kSphere;
    shape.radius = PositiveAttr(s, "radius", where + "/sphere");
  } else if (kind == "box") {
    shape.kind = Shape::Kind::kBox;
    shape.size = ParseVec3(s->Attribute("size"), where + "/box size");
    if ((shape.size.array() <= 0).any()) Fail(where + "/box", "size must be positive");
  } else if (kind == "cylinder" || kind == "capsule") {
    shape.kind = kind == "cylinder" ? Shape::Kind::kCylinder : Shape::Kind::kCapsule;
    shape.radius = PositiveAttr(s, "radius", where + "/" + kind);
    shape.length = PositiveAttr(s, "length", where + "/" + kind);
  } else {
    Fail(where, "unsupported pad geometry <" + kind + "> (sphere, box, cylinder, capsule)");
  }
  return shape;
}

std::vector<std::string> SplitWords(const char* text) {
  std::vector<std::string> out;
  if (!text) return out;
  std::istringstream ss(text);
  for (std::string w; ss >> w;) out.push_back(w);
  return out;
}

Finger ParseFinger(const char* text, const std::string& where) {
  if (!text) return Finger::kNone;
  const std::string s(text);
  for (int i = 0; i <= static_cast<int>(Finger::kNone); ++i) {
    if (s == FingerName(static_cast<Finger>(i))) return static_cast<Finger>(i);
  }
  Fail(where, "finger '" + s + "' is not one of thumb, index, middle, ring, little");
}

bool IsCapsuleName(const std::string& n) { return n.rfind("capsule", 0) == 0; }

void CheckInertial(const urdf::Link& l, LinkInfo* out) {
  if (!l.inertial) return;
  const auto& in = *l.inertial;
  const std::string where = "link '" + l.name + "' inertial";
  if (!std::isfinite(in.mass) || in.mass <= 0) Fail(where, "mass must be finite and > 0");
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!I.allFinite()) Fail(where, "inertia is not finite");
  const Eigen::Isometry3d X = ToIsometry(in.origin);
  // store the inertia in link axes
  out->inertial.mass = in.mass;
  out->inertial.com_L = X.translation();
  out->inertial.inertia = X.linear() * I * X.linear().transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
  if (es.eigenvalues().minCoeff() <= 0) Fail(where, "inertia is not positive definite");
}

void ConvertCollisions(const urdf::Link& l, LinkInfo* out) {
  for (const auto& c : l.collision_array) {
    if (!c || !c->geometry) continue;
    const std::string where = "link '" + l.name + "' collision '" + c->name + "'";
    Shape s;
    s.X_LS = ToIsometry(c->origin);
    switch (c->geometry->type) {
      case urdf::Geometry::SPHERE:
        s.kind = Shape::Kind::kSphere;
        s.radius = static_cast<urdf::Sphere&>(*c->geometry).radius;
        break;
      case urdf::Geometry::BOX: {
        const auto& d = static_cast<urdf::Box&>(*c->geometry).dim;
        s.kind = Shape::Kind::kBox;
        s.size = Eigen::Vector3d(d.x, d.y, d.z);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cy = static_cast<urdf::Cylinder&>(*c->geometry);
        s.kind = IsCapsuleName(c->name) ? Shape::Kind::kCapsule : Shape::Kind::kCylinder;
        s.radius = cy.radius;
        s.length = cy.length;
        break;
      }
      default: Fail(where, "mesh collision geometry is not supported for the hand");
    }
    if (!std::isfinite(s.radius) || s.radius < 0 || !std::isfinite(s.length) || s.length < 0 ||
        !s.size.allFinite() || (s.size.array() < 0).any()) {
      Fail(where, "geometry sizes must be finite and non-negative");
    }
    out->collisions.push_back(s);
  }
}

}  // namespace

// <tactex> extension: grouping, home pose, RCPs and pads
void UrdfParser::ParseExtension(const XMLElement* robot, HandDescription* d) {
  const XMLElement* ext = robot->FirstChildElement("tactex");
  if (!ext) Fail("<tactex>", "extension element is missing (RCPs and pads are declared there)");
  if (ext->NextSiblingElement("tactex")) Fail("<tactex>", "appears more than once");
  d->home_q_ = Eigen::VectorXd();  // sized in Finalize
  for (const XMLElement* e = ext->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Name();
    if (tag == "arm") {
      for (const auto& jn : SplitWords(e->Attribute("joints"))) {
        const int j = d->FindJoint(jn);
        if (j < 0) Fail("<tactex><arm>", "joint '" + jn + "' is not defined");
        d->arm_joint_names_.push_back(jn);
      }
    } else if (tag == "palm") {
      const char* jn = e->Attribute("joint");
      if (!jn || d->FindJoint(jn) < 0) Fail("<tactex><palm>", std::string("joint '") + (jn ? jn : "") + "' is not defined");
      d->palm_joint_name_ = jn;
    } else if (tag == "home") {
      const char* jn = e->Attribute("joint");
      double v = 0.0;
      if (!jn || d->FindJoint(jn) < 0) Fail("<tactex><home>", std::string("joint '") + (jn ? jn : "") + "' is not defined");
      if (e->QueryDoubleAttribute("position", &v) != tinyxml2::XML_SUCCESS || !std::isfinite(v)) {
        Fail(std::string("<tactex><home joint='") + jn + "'>", "position is missing or not finite");
      }
      d->home_positions_.emplace_back(jn, v);
    } else if (tag == "rcp") {
      ParseRcp(e, d);
    } else if (tag == "pad") {
      ParsePad(e, d);
    } else {
      Fail("<tactex>", "unknown child element <" + tag + ">");
    }
  }
}

void UrdfParser::ParseRcp(const XMLElement* e, HandDescription* d) {
  RcpInfo r;
  r.name = e->Attribute("name") ? e->Attribute("name") : "";
  const std::string where = "<tactex><rcp name='" + r.name + "'>";
  if (r.name.empty()) Fail(where, "has no name");
  if (d->FindRcp(r.name) >= 0) Fail(where, "is declared twice");
  const char* ln = e->Attribute("link");
  r.link = ln ? d->FindLink(ln) : -1;
  if (r.link < 0) Fail(where, std::string("link '") + (ln ? ln : "") + "' is not defined");
  r.p_L = e->Attribute("xyz") ? ParseVec3(e->Attribute("xyz"), where + " xyz") : Eigen::Vector3d::Zero();
  r.finger = ParseFinger(e->Attribute("finger"), where);
  if (const char* pj = e->Attribute("plane_joint")) {
    r.plane_joint = d->FindJoint(pj);
    if (r.plane_joint < 0) Fail(where, std::string("plane_joint '") + pj + "' is not defined");
  }
  if (const char* pad = e->Attribute("pad")) d->rcp_pad_names_.emplace_back(r.name, pad);
  if (r.finger != Finger::kNone && r.plane_joint < 0) Fail(where, "a finger RCP needs a plane_joint");
  d->rcps_.push_back(r);
}

void UrdfParser::ParsePad(const XMLElement* e, HandDescription* d) {
  PadInfo p;
  p.name = e->Attribute("name") ? e->Attribute("name") : "";
  const std::string where = "<tactex><pad name='" + p.name + "'>";
  if (p.name.empty()) Fail(where, "has no name");
  if (d->FindPad(p.name) >= 0) Fail(where, "is declared twice");
  const char* ln = e->Attribute("link");
  p.link = ln ? d->FindLink(ln) : -1;
  if (p.link < 0) Fail(where, std::string("link '") + (ln ? ln : "") + "' is not defined");
  p.shape = ParsePadGeometry(e, where);
  p.shape.X_LS = ParseOrigin(e, where);
  p.is_palm = e->BoolAttribute("palm", false);
  if (const XMLElement* n = e->FirstChildElement("normal")) {
    p.normal_S = ParseVec3(n->Attribute("xyz"), where + "/normal xyz");
    if (p.normal_S.norm() < 1e-9) Fail(where + "/normal", "must not be zero");
    p.normal_S.normalize();
  }
  d->pads_.push_back(p);
}

std::shared_ptr<const HandDescription> UrdfParser::Parse(const std::string& xml) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str()) != tinyxml2::XML_SUCCESS) {
    Fail("document", std::string("is not well-formed XML: ") + doc.ErrorStr());
  }
  const XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) Fail("document", "has no <robot> element");

  // structural checks first, so errors name the element (urdfdom only logs)
  std::map<std::string, bool> link_names;
  for (auto* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    if (!l->Attribute("name")) Fail("<link>", "has no name");
    link_names[l->Attribute("name")] = true;
  }
  for (auto* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const std::string jn = j->Attribute("name") ? j->Attribute("name") : "?";
    for (const char* tag : {"parent", "child"}) {
      const XMLElement* e = j->FirstChildElement(tag);
      const char* ln = e ? e->Attribute("link") : nullptr;
      if (!ln) Fail("joint '" + jn + "'", std::string("has no <") + tag + " link=...>");
      if (!link_names.count(ln)) Fail("joint '" + jn + "'", std::string(tag) + " link '" + ln + "' is not defined");
    }
    for (const char* tag : {"limit", "dynamics"}) {
      const XMLElement* e = j->FirstChildElement(tag);
      for (const tinyxml2::XMLAttribute* a = e ? e->FirstAttribute() : nullptr; a; a = a->Next()) {
        double v = 0.0;
        if (a->QueryDoubleValue(&v) != tinyxml2::XML_SUCCESS || !std::isfinite(v)) {
          Fail("joint '" + jn + "' <" + tag + ">", std::string(a->Name()) + " '" + a->Value() + "' is not a finite number");
        }
      }
    }
  }

  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model || !model->getRoot()) Fail("document", "rejected by urdfdom (see the message above)");

  auto d = std::shared_ptr<HandDescription>(new HandDescription());
  d->name_ = model->getName();
  std::map<std::string, int> link_index;
  std::vector<std::pair<int, std::string>> mimic_leaders;
  // breadth-first from the root gives a topological joint order
  std::deque<urdf::LinkConstSharedPtr> queue{model->getRoot()};
  while (!queue.empty()) {
    auto l = queue.front();
    queue.pop_front();
    LinkInfo li;
    li.name = l->name;
    CheckInertial(*l, &li);
    ConvertCollisions(*l, &li);
    const int index = static_cast<int>(d->links_.size());
    link_index[l->name] = index;
    if (auto pj = l->parent_joint) {
      const std::string where = "joint '" + pj->name + "'";
      JointInfo ji;
      ji.name = pj->name;
      switch (pj->type) {
        case urdf::Joint::REVOLUTE: ji.type = JointInfo::Type::kRevolute; break;
        case urdf::Joint::CONTINUOUS: ji.type = JointInfo::Type::kContinuous; break;
        case urdf::Joint::PRISMATIC: ji.type = JointInfo::Type::kPrismatic; break;
        case urdf::Joint::FIXED: ji.type = JointInfo::Type::kFixed; break;
        default: Fail(where, "type is not revolute, continuous, prismatic or fixed");
      }
      ji.parent_link = link_index.at(pj->parent_link_name);
      ji.child_link = index;
      ji.X_PJ = ToIsometry(pj->parent_to_joint_origin_transform);
      ji.axis_J = Eigen::Vector3d(pj->axis.x, pj->axis.y, pj->axis.z);
      if (ji.type != JointInfo::Type::kFixed) {
        if (!ji.axis_J.allFinite() || ji.axis_J.norm() < 1e-9) Fail(where, "axis is zero or not finite");
        ji.axis_J.normalize();
      }
      if (!ji.X_PJ.matrix().allFinite()) Fail(where, "origin is not finite");
      if (pj->limits) {
        ji.lower = pj->limits->lower;
        ji.upper = pj->limits->upper;
        ji.max_velocity = pj->limits->velocity;
        ji.max_effort = pj->limits->effort;
      }
      if (ji.type == JointInfo::Type::kContinuous) {
        ji.lower = -std::numeric_limits<double>::infinity();
        ji.upper = std::numeric_limits<double>::infinity();
      }
      if (pj->dynamics) {
        ji.damping = pj->dynamics->damping;
        ji.friction = pj->dynamics->friction;
      }
      if (pj->mimic) {
        MimicInfo m;
        m.multiplier = pj->mimic->multiplier;
        m.offset = pj->mimic->offset;
        ji.mimic = m;
        mimic_leaders.emplace_back(static_cast<int>(d->joints_.size()), pj->mimic->joint_name);
      }
      d->links_.push_back(li);
      d->links_.back().parent_joint = static_cast<int>(d->joints_.size());
      d->joints_.push_back(ji);
    } else {
      d->links_.push_back(li);
      d->root_link_ = index;
    }
    for (const auto& c : l->child_links) queue.push_back(c);
  }

  for (const auto& [joint, leader] : mimic_leaders) {
    const int li = d->FindJoint(leader);
    if (li < 0) Fail("joint '" + d->joints_[joint].name + "' mimic", "leader joint '" + leader + "' is not defined");
    d->joints_[joint].mimic->joint = li;
  }
  ParseExtension(robot, d.get());
  d->Finalize();
  return d;
}

}  // namespace tactex::hal
