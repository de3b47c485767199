// GLSL sources under shaders/, a small #include preprocessor, and program building.
// Each file is included once; "#line N k" keeps the driver's line numbers, and k indexes the list
// of files so compile and link errors can name the file and line they come from.
#pragma once
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "gl/gl.hpp"

namespace ew {

struct ShaderError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct PreprocessedShader {
  std::string text;
  std::vector<std::string> files;  // index = source-string number in #line directives
};

// Returns a file's text, or nothing when it cannot be read.
using ReadFile = std::function<std::optional<std::string>(const std::string& path)>;

// Resolves #include "path" (relative to the shader root) in `file`, once per file. `defines` are
// placed right after the #version line, which must open the file. Throws ShaderError naming the
// file and line on a missing include, a malformed directive or a missing #version.
PreprocessedShader preprocessShader(const std::string& file, const std::string& defines, const ReadFile& read);

// Rewrites driver log lines such as "0:12(5): error: ..." (Mesa) or "0(12) : error ..." (NVIDIA)
// into "gbuffer/gbuffer.frag:12: error: ...".
std::string mapShaderLog(const std::string& log, const std::vector<std::string>& files);

std::filesystem::path shaderRoot();  // $EDELWEISS_SHADERS, else the source tree's shaders/

struct ShaderStage {
  GLenum type;
  std::string file;  // relative to shaderRoot()
};

// Compiles and links; throws ShaderError with the mapped log on failure.
gl::Program buildProgram(std::string_view label, const std::vector<ShaderStage>& stages,
                         const std::string& defines = {});

// The location of a uniform the caller sets; throws ShaderError naming the program (by its label)
// and the uniform when the program has no such active uniform: misspelt, or unused and optimised
// away, either way the value the pass sets would go nowhere.
GLint requireUniform(const gl::Program& program, std::string_view name);

}  // namespace ew
