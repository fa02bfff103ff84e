#pragma once

#include <string>
#include <vector>

#include "tactex/exploration/types.hpp"

namespace tactex::exploration {

/// Write the contact cloud, one point per contact in the cloud's order, with the fields
/// x y z (float32, metres, world frame), the outward normal (float32; NaN where the contact has
/// no normal), pad (int32, the HandDescription pad index, -1 = none) and step (int32, the
/// control period of the contact). PCD: binary v0.7, fields x y z normal_x normal_y normal_z
/// pad step. PLY: binary little-endian, one `vertex` element with x y z nx ny nz pad step and
/// nothing else. An empty cloud gives a valid file without points. Return false (and leave no
/// half file behind) on failure.
bool WriteCloudPcd(const std::string& path, const std::vector<ContactPoint>& cloud);
bool WriteCloudPly(const std::string& path, const std::vector<ContactPoint>& cloud);
/// Read a cloud written by the two above (PCD or PLY by extension): positions and normals as
/// the float32 values in the file, has_normal = the normal is finite (n_W zero otherwise), pad
/// and step as written. False when the file cannot be read or lacks one of the eight fields.
bool ReadCloud(const std::string& path, std::vector<ContactPoint>* cloud);

}  // namespace tactex::exploration
