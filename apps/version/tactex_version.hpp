#pragma once
// tactex's version and the source it was built from (generated at build time
// by cmake/TactexVersion.cmake), for --version and report.json.
#include <string>

namespace tactex {

/// The project version, e.g. "0.1.0".
const char* Version();
/// The git commit the build came from (12 hex digits, "+dirty" with local
/// changes), or "unknown" outside a git checkout.
const char* Commit();
/// One line for --version: "<program> <version> (commit <commit>)".
std::string VersionLine(const std::string& program);

}  // namespace tactex
