// version.h — the program version recorded in the files FacePlay writes for people to keep (review results
// headers, fidelity reports): "FacePlay <CMake project version>".
#pragma once
#include <string>

namespace fplay::core {

std::string programVersion();

}  // namespace fplay::core
