// shader_program.cpp — glCompileShader / glLinkProgram with info logs in the error message.
#include "render/shader_program.h"

#include <epoxy/gl.h>

#include <vector>

#include "render/gl_check.h"

namespace fplay::render {

namespace {
/// The info log of a shader or program object (getiv / getInfoLog: the shader or the program pair of GL calls).
template <class GetIv, class GetLog>
std::string infoLog(GLuint object, GetIv getiv, GetLog getLog) {
  GLint len = 0;
  getiv(object, GL_INFO_LOG_LENGTH, &len);
  std::vector<char> log(static_cast<std::size_t>(len > 1 ? len : 1), '\0');
  getLog(object, len, nullptr, log.data());
  return log.data();
}

GLuint compile(GLenum type, const char* src, const std::string& what) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    const std::string log = infoLog(s, glGetShaderiv, glGetShaderInfoLog);
    glDeleteShader(s);
    throw GlError(what + ": compile failed: " + log);
  }
  return s;
}
}  // namespace

ShaderProgram::ShaderProgram(const std::string& name, const char* vs, const char* fs) {
  const GLuint v = compile(GL_VERTEX_SHADER, vs, name + ".vert");
  GLuint f = 0;
  try {
    f = compile(GL_FRAGMENT_SHADER, fs, name + ".frag");
  } catch (...) {
    glDeleteShader(v);
    throw;
  }
  program_ = glCreateProgram();
  glAttachShader(program_, v);
  glAttachShader(program_, f);
  glLinkProgram(program_);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) {
    const std::string log = infoLog(program_, glGetProgramiv, glGetProgramInfoLog);
    glDeleteProgram(program_);
    throw GlError(name + ": link failed: " + log);
  }
}

ShaderProgram::~ShaderProgram() { glDeleteProgram(program_); }

void ShaderProgram::use() const { glUseProgram(program_); }
void ShaderProgram::set(const char* u, int v) const { glUniform1i(glGetUniformLocation(program_, u), v); }
void ShaderProgram::set(const char* u, float v) const { glUniform1f(glGetUniformLocation(program_, u), v); }
void ShaderProgram::set(const char* u, const Eigen::Vector3f& v) const {
  glUniform3f(glGetUniformLocation(program_, u), v.x(), v.y(), v.z());
}
void ShaderProgram::set(const char* u, const Eigen::Vector4f& v) const {
  glUniform4f(glGetUniformLocation(program_, u), v.x(), v.y(), v.z(), v.w());
}
void ShaderProgram::set(const char* u, const Eigen::Matrix3f& m) const {
  glUniformMatrix3fv(glGetUniformLocation(program_, u), 1, GL_FALSE, m.data());  // Eigen is column-major like GL
}
void ShaderProgram::set(const char* u, const Eigen::Matrix4f& m) const {
  glUniformMatrix4fv(glGetUniformLocation(program_, u), 1, GL_FALSE, m.data());
}

}  // namespace fplay::render
