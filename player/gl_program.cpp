#include "gl_program.h"

#include <vector>

#include "cslf/error.h"

namespace cslf {

namespace {
GLuint compile(GLenum stage, const std::string& source, const char* name) {
    const GLuint s = glCreateShader(stage);
    const char* text = source.c_str();
    glShaderSource(s, 1, &text, nullptr);
    glCompileShader(s);
    GLint ok = GL_FALSE, length = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    glGetShaderiv(s, GL_INFO_LOG_LENGTH, &length);
    if (!ok) {
        std::vector<char> log(static_cast<std::size_t>(std::max(length, 1)));
        glGetShaderInfoLog(s, length, nullptr, log.data());
        glDeleteShader(s);
        throw Error(std::string("shader ") + name + " does not compile:\n" + log.data());
    }
    return s;
}
}  // namespace

GlProgram::GlProgram(const std::string& vertexSource, const std::string& fragmentSource) {
    const GLuint vs = compile(GL_VERTEX_SHADER, vertexSource, "light_field.vert");
    const GLuint fs = compile(GL_FRAGMENT_SHADER, fragmentSource, "light_field.frag");
    id_ = glCreateProgram();
    glAttachShader(id_, vs);
    glAttachShader(id_, fs);
    glLinkProgram(id_);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = GL_FALSE, length = 0;
    glGetProgramiv(id_, GL_LINK_STATUS, &ok);
    if (!ok) {
        glGetProgramiv(id_, GL_INFO_LOG_LENGTH, &length);
        std::vector<char> log(static_cast<std::size_t>(std::max(length, 1)));
        glGetProgramInfoLog(id_, length, nullptr, log.data());
        glDeleteProgram(id_);
        throw Error(std::string("light-field shaders do not link:\n") + log.data());
    }
}

GlProgram::~GlProgram() { glDeleteProgram(id_); }

}  // namespace cslf
