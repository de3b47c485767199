#include "gl/shader.hpp"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace ew {

namespace {
struct Preprocessor {
  const ReadFile& read;
  PreprocessedShader out;
  std::set<std::string> included;

  int fileIndex(const std::string& file) {
    out.files.push_back(file);
    return static_cast<int>(out.files.size() - 1);
  }

  // Appends `file`'s text with includes resolved. `top` files carry the #version line.
  void expand(const std::string& file, const std::string& from, const std::string& defines, bool top) {
    if (!included.insert(file).second) return;
    auto text = read(file);
    if (!text) throw ShaderError(from + "cannot read shader file '" + file + "'");
    const int index = fileIndex(file);
    std::istringstream in(*text);
    std::string line;
    int lineNo = 0;
    bool versionSeen = !top;
    if (!top) out.text += "#line 1 " + std::to_string(index) + "\n";
    while (std::getline(in, line)) {
      ++lineNo;
      const auto first = line.find_first_not_of(" \t");
      const std::string_view body = first == std::string::npos ? std::string_view{} : std::string_view(line).substr(first);
      const std::string where = file + ":" + std::to_string(lineNo) + ": ";
      if (!versionSeen) {
        if (body.empty() || body.starts_with("//")) continue;
        if (!body.starts_with("#version"))
          throw ShaderError(where + "a shader must start with #version");
        out.text += line + "\n" + defines;
        if (!defines.empty() && defines.back() != '\n') out.text += "\n";
        out.text += "#line " + std::to_string(lineNo + 1) + " " + std::to_string(index) + "\n";
        versionSeen = true;
        continue;
      }
      if (body.starts_with("#include")) {
        const auto open = body.find('"');
        const auto close = open == std::string_view::npos ? open : body.find('"', open + 1);
        if (close == std::string_view::npos || close == open + 1)
          throw ShaderError(where + "malformed #include, expected #include \"path\"");
        const std::string target(body.substr(open + 1, close - open - 1));
        if (target.find("..") != std::string::npos || target.front() == '/')
          throw ShaderError(where + "#include path must stay inside the shader root: '" + target + "'");
        expand(target, where, {}, false);
        out.text += "#line " + std::to_string(lineNo + 1) + " " + std::to_string(index) + "\n";
        continue;
      }
      out.text += line + "\n";
    }
    if (!versionSeen) throw ShaderError(file + ":1: a shader must start with #version");
  }
};
}  // namespace

PreprocessedShader preprocessShader(const std::string& file, const std::string& defines, const ReadFile& read) {
  Preprocessor p{read, {}, {}};
  p.expand(file, "", defines, true);
  return std::move(p.out);
}

std::string mapShaderLog(const std::string& log, const std::vector<std::string>& files) {
  static const std::regex mesa(R"(^(\d+):(\d+)\(\d+\):\s*(.*)$)");
  static const std::regex nvidia(R"(^(\d+)\((\d+)\)\s*:\s*(.*)$)");
  std::istringstream in(log);
  std::string line, out;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, mesa) || std::regex_match(line, m, nvidia)) {
      const size_t index = std::stoul(m[1]);
      const std::string name = index < files.size() ? files[index] : "<string " + m[1].str() + ">";
      out += name + ":" + m[2].str() + ": " + m[3].str() + "\n";
    } else if (!line.empty()) {
      out += line + "\n";
    }
  }
  return out;
}

std::filesystem::path shaderRoot() {
  if (const char* env = std::getenv("EDELWEISS_SHADERS"); env && *env) return env;
  return EDELWEISS_SHADER_DIR;
}

namespace {
// Relative paths are under the shader root; an absolute one (a test's own shader) is taken as is.
std::optional<std::string> readShaderFile(const std::string& path) {
  std::ifstream f(shaderRoot() / path, std::ios::binary);
  if (!f) return std::nullopt;
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string infoLog(GLuint object, bool program) {
  GLint length = 0;
  program ? glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length) : glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
  std::string log(static_cast<size_t>(std::max(length, 1)), '\0');
  program ? glGetProgramInfoLog(object, length, nullptr, log.data())
          : glGetShaderInfoLog(object, length, nullptr, log.data());
  log.resize(std::strlen(log.c_str()));
  return log;
}
}  // namespace

gl::Program buildProgram(std::string_view label, const std::vector<ShaderStage>& stages, const std::string& defines) {
  gl::Program program(glCreateProgram());
  gl::label(GL_PROGRAM, program.id(), label);
  std::vector<gl::Shader> shaders;
  std::vector<std::string> allFiles;
  for (const auto& stage : stages) {
    PreprocessedShader src;
    try {
      src = preprocessShader(stage.file, defines, readShaderFile);
    } catch (const ShaderError& e) {
      throw ShaderError("program '" + std::string(label) + "': " + e.what() + " (shader root " + shaderRoot().string() + ")");
    }
    gl::Shader shader(glCreateShader(stage.type));
    gl::label(GL_SHADER, shader.id(), stage.file);
    const char* text = src.text.c_str();
    glShaderSource(shader.id(), 1, &text, nullptr);
    glCompileShader(shader.id());
    GLint ok = 0;
    glGetShaderiv(shader.id(), GL_COMPILE_STATUS, &ok);
    if (!ok)
      throw ShaderError("shader compile failed in program '" + std::string(label) + "':\n" +
                        mapShaderLog(infoLog(shader.id(), false), src.files));
    glAttachShader(program.id(), shader.id());
    shaders.push_back(std::move(shader));
    allFiles.insert(allFiles.end(), src.files.begin(), src.files.end());
  }
  glLinkProgram(program.id());
  GLint ok = 0;
  glGetProgramiv(program.id(), GL_LINK_STATUS, &ok);
  if (!ok) {
    std::string files;
    for (const auto& s : stages) files += " " + s.file;
    throw ShaderError("shader link failed in program '" + std::string(label) + "' (" + files.substr(1) +
                      "):\n" + infoLog(program.id(), true));
  }
  for (const auto& s : shaders) glDetachShader(program.id(), s.id());
  return program;
}

GLint requireUniform(const gl::Program& program, std::string_view name) {
  const std::string n(name);
  const GLint location = glGetUniformLocation(program.id(), n.c_str());
  if (location < 0) {
    char label[128] = {};
    glGetObjectLabel(GL_PROGRAM, program.id(), sizeof label, nullptr, label);
    throw ShaderError("program '" + std::string(label) + "' has no active uniform '" + n + "'");
  }
  return location;
}

}  // namespace ew
