#include "core/common/version.h"

// Generated into the build tree by cmake/HgptBuildVersion.cmake; only this
// file includes it, so a new commit recompiles this file alone.
#include "core/common/build_version.h"

namespace hgpt {

std::string BuildVersion() { return HGPT_BUILD_VERSION; }

std::string ProjectVersion() { return HGPT_PROJECT_VERSION; }

}  // namespace hgpt
