// gltf_extras.h — glTF `extras` values ↔ JSON, for the FacePlay schema in the root extras.fplay and mesh.extras
// (docs/rig-format.md). Shared by the reader (gltf_read.cpp) and the writer (gltf_write.cpp); not a public API.
#pragma once
#include <tiny_gltf.h>

#include <nlohmann/json.hpp>

namespace fplay::core {

/// A tinygltf extras value as JSON (numbers keep their int / real type; unknown types become null).
nlohmann::json toJson(const tinygltf::Value& v);

/// JSON as a tinygltf extras value (integers outside the int range become reals).
tinygltf::Value toValue(const nlohmann::json& j);

}  // namespace fplay::core
