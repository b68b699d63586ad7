// What the command-line tests share: the twin binary under test, and the scene
// tests' helpers.
#pragma once

#include <string>

#include "scene_test_util.h"

namespace twin {

using testing::RunCommand;
using testing::SourcePath;
using testing::TempDir;

inline const std::string kTwin = TWIN_BINARY;

}  // namespace twin
