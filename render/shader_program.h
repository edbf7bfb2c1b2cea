// shader_program.h — a linked GLSL 330 program from vertex + fragment source, with uniform setters by name.
#pragma once
#include <Eigen/Core>
#include <string>

namespace fplay::render {

class ShaderProgram {
 public:
  /// Compiles and links. Throws GlError("<name>.vert: compile failed: <info log>") or "<name>: link failed: ...".
  ShaderProgram(const std::string& name, const char* vertexSource, const char* fragmentSource);
  ~ShaderProgram();
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  void use() const;
  // Uniform setters (program must be in use); unknown names are ignored (GL returns location −1).
  void set(const char* uniform, int v) const;
  void set(const char* uniform, float v) const;
  void set(const char* uniform, const Eigen::Vector3f& v) const;
  void set(const char* uniform, const Eigen::Vector4f& v) const;
  void set(const char* uniform, const Eigen::Matrix3f& m) const;
  void set(const char* uniform, const Eigen::Matrix4f& m) const;
  unsigned id() const { return program_; }

 private:
  unsigned program_ = 0;
};

}  // namespace fplay::render
