#pragma once
// The version of this build, as `hgptrack --version` prints it and as every
// output file records it (key `hgptrack_version`; docs/formats.md).

#include <string>

namespace hgpt {

// "0.1.0 (git 4460780-dirty)": the project version and `git describe
// --always --dirty --tags` of the source tree at build time; "0.1.0 (no git)"
// when it was built without git or from a tree without .git.
std::string BuildVersion();

// The project version alone ("0.1.0", from CMakeLists.txt).
std::string ProjectVersion();

}  // namespace hgpt
