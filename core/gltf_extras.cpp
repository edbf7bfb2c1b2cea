// gltf_extras.cpp — tinygltf::Value ↔ nlohmann::json (gltf_extras.h).
#include "core/gltf_extras.h"

#include <limits>

namespace fplay::core {

using nlohmann::json;

json toJson(const tinygltf::Value& v) {
  switch (v.Type()) {
    case tinygltf::NULL_TYPE:
      return nullptr;
    case tinygltf::BOOL_TYPE:
      return v.Get<bool>();
    case tinygltf::INT_TYPE:
      return v.Get<int>();
    case tinygltf::REAL_TYPE:
      return v.Get<double>();
    case tinygltf::STRING_TYPE:
      return v.Get<std::string>();
    case tinygltf::ARRAY_TYPE: {
      json a = json::array();
      for (size_t i = 0; i < v.ArrayLen(); ++i) a.push_back(toJson(v.Get(static_cast<int>(i))));
      return a;
    }
    case tinygltf::OBJECT_TYPE: {
      json o = json::object();
      for (const auto& k : v.Keys()) o[k] = toJson(v.Get(k));
      return o;
    }
    default:
      return nullptr;
  }
}

tinygltf::Value toValue(const json& j) {
  if (j.is_null()) return tinygltf::Value();
  if (j.is_boolean()) return tinygltf::Value(j.get<bool>());
  if (j.is_number_integer() || j.is_number_unsigned()) {
    const auto i = j.get<long long>();
    if (i >= std::numeric_limits<int>::min() && i <= std::numeric_limits<int>::max())
      return tinygltf::Value(static_cast<int>(i));
    return tinygltf::Value(static_cast<double>(i));
  }
  if (j.is_number()) return tinygltf::Value(j.get<double>());
  if (j.is_string()) return tinygltf::Value(j.get<std::string>());
  if (j.is_array()) {
    tinygltf::Value::Array a;
    a.reserve(j.size());
    for (const auto& e : j) a.push_back(toValue(e));
    return tinygltf::Value(std::move(a));
  }
  tinygltf::Value::Object o;
  for (auto it = j.begin(); it != j.end(); ++it) o[it.key()] = toValue(it.value());
  return tinygltf::Value(std::move(o));
}

}  // namespace fplay::core
