#pragma once

#include <string>
#include <vector>

#include "tactex/exploration/types.hpp"

namespace tactex::exploration {

/// Writes the contact cloud with PCL (x y z, normal where known, pad index as
/// "label"). Return false (and leave no half file behind) on failure.
bool WriteCloudPcd(const std::string& path, const std::vector<ContactPoint>& cloud);
bool WriteCloudPly(const std::string& path, const std::vector<ContactPoint>& cloud);
/// Reads a cloud written by the two above (PCD or PLY by extension).
bool ReadCloud(const std::string& path, std::vector<ContactPoint>* cloud);

}  // namespace tactex::exploration
