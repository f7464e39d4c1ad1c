// What build a binary is: the project's version and the git commit it was built from. The
// values are generated at build time (interfaces/node/build_info.cmake writes
// build_info_values.cpp into the build tree, and rewrites it only when the commit or the
// version changed, so that an unchanged tree relinks nothing). Target hil_build_info.
#pragma once

namespace hil::build {

/// The project's version, CMake's PROJECT_VERSION, e.g. "0.1.0".
const char* Version();

/// The commit the binary was built from: `git rev-parse --short=12 HEAD`, with "-dirty" appended
/// when tracked files differ from it; "unknown" when the source tree is not a git checkout (or
/// git is not installed).
const char* Commit();

}  // namespace hil::build
