#pragma once

#include <memory>
#include <string>

#include "tactex/hal/hand_description.hpp"

namespace tinyxml2 {
class XMLElement;
}

namespace tactex::hal {

/// Builds a HandDescription from URDF text: the kinematic tree through
/// urdfdom, the <tactex> extension (RCPs, pads, arm/palm grouping, home
/// pose) through tinyxml2. Throws std::invalid_argument naming the element.
class UrdfParser {
 public:
  static std::shared_ptr<const HandDescription> Parse(const std::string& xml);

 private:
  static void ParseExtension(const tinyxml2::XMLElement* robot, HandDescription* d);
  static void ParseRcp(const tinyxml2::XMLElement* e, HandDescription* d);
  static void ParsePad(const tinyxml2::XMLElement* e, HandDescription* d);
};

}  // namespace tactex::hal
