#include "scenes/gl_util.h"

#include <sstream>
#include <vector>

#include "scenes/renderer.h"

namespace heli::scenes {
namespace {

std::string InfoLog(GLuint object, bool is_program) {
  GLint length = 0;
  if (is_program) {
    glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
  } else {
    glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
  }
  std::vector<char> log(static_cast<size_t>(length > 0 ? length : 1), '\0');
  if (is_program) {
    glGetProgramInfoLog(object, static_cast<GLsizei>(log.size()), nullptr, log.data());
  } else {
    glGetShaderInfoLog(object, static_cast<GLsizei>(log.size()), nullptr, log.data());
  }
  return log.data();
}

GLuint Compile(GLenum stage, const char* source) {
  const GLuint shader = glCreateShader(stage);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = InfoLog(shader, false);
    glDeleteShader(shader);
    throw RenderError(std::string("GL: ") + (stage == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                          " shader does not compile: " + log, false);
  }
  return shader;
}

}  // namespace

void ThrowIfGlError(const char* where) {
  const GLenum error = glGetError();
  if (error == GL_NO_ERROR) return;
  while (glGetError() != GL_NO_ERROR) {}  // drain, so the next check starts clean
  std::ostringstream os;
  os << "GL: error 0x" << std::hex << error << " in " << where;
  throw RenderError(os.str(), false);
}

bool HasGlExtension(const char* name) {
  GLint count = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &count);
  for (GLint i = 0; i < count; ++i) {
    const auto* ext = reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(i)));
    if (ext != nullptr && std::string(ext) == name) return true;
  }
  return false;
}

GLuint BuildProgram(const char* vertex_source, const char* fragment_source) {
  const GLuint vs = Compile(GL_VERTEX_SHADER, vertex_source);
  GLuint fs = 0;
  try {
    fs = Compile(GL_FRAGMENT_SHADER, fragment_source);
  } catch (const RenderError&) {
    glDeleteShader(vs);
    throw;
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);  // flagged; freed with the program
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = InfoLog(program, true);
    glDeleteProgram(program);
    throw RenderError("GL: program does not link: " + log, false);
  }
  return program;
}

}  // namespace heli::scenes
