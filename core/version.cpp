// version.cpp — FPLAY_VERSION comes from core/CMakeLists.txt (this file only, so a version bump rebuilds one object).
#include "core/version.h"

#ifndef FPLAY_VERSION
#error "FPLAY_VERSION must be defined by the build (core/CMakeLists.txt)"
#endif

namespace fplay::core {

std::string programVersion() { return std::string("FacePlay ") + FPLAY_VERSION; }

}  // namespace fplay::core
