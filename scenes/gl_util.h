#pragma once
// Small OpenGL ES 3 helpers shared by the render passes; a context must be current.
#include <GLES3/gl3.h>

#include <string>

namespace heli::scenes {

/// Throws RenderError naming `where` when GL has recorded an error.
void ThrowIfGlError(const char* where);

/// Whether the current context offers the GL extension `name`.
bool HasGlExtension(const char* name);

/// Compiles and links a program from GLSL ES 3.00 sources; RenderError with the info log.
GLuint BuildProgram(const char* vertex_source, const char* fragment_source);

}  // namespace heli::scenes
