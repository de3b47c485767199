// Compile and link errors name the file and the line, through #include.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>

#include "gl/shader.hpp"
#include "gl_test.hpp"

namespace ew {
namespace {

// Sets an environment variable for one scope and puts back what was there (or its absence).
class ScopedEnv {
public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_)
      setenv(name_, old_->c_str(), 1);
    else
      unsetenv(name_);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

private:
  const char* name_;
  std::optional<std::string> old_;
};

class ShaderErrors : public test::GlTest {
protected:
  void SetUp() override {
    test::GlTest::SetUp();
    dir = std::filesystem::temp_directory_path() / ("edelweiss-shaders-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir / "inc");
    root.emplace("EDELWEISS_SHADERS", dir.string());
  }
  void TearDown() override {
    root.reset();  // as it was: later tests in this process read their shaders from there
    std::filesystem::remove_all(dir);
    test::GlTest::TearDown();
  }
  void write(const std::string& name, const std::string& text) { std::ofstream(dir / name) << text; }
  std::string errorOf(const std::vector<ShaderStage>& stages) {
    try {
      buildProgram("Test.Broken", stages);
    } catch (const ShaderError& e) {
      gl::resetDebugErrorCount();  // Mesa also reports the compile error it was asked to make
      return e.what();
    }
    return "";
  }
  std::filesystem::path dir;
  std::optional<ScopedEnv> root;
};

TEST_F(ShaderErrors, CompileErrorNamesTheIncludedFileAndLine) {
  write("main.frag", "#version 450 core\n#include \"inc/bad.glsl\"\nout vec4 o;\nvoid main() { o = vec4(f()); }\n");
  write("inc/bad.glsl", "// fine\nfloat f() { return undefined_thing; }\n");
  const std::string e = errorOf({{GL_FRAGMENT_SHADER, "main.frag"}});
  EXPECT_NE(e.find("Test.Broken"), std::string::npos) << e;
  EXPECT_NE(e.find("inc/bad.glsl:2:"), std::string::npos) << e;
}

TEST_F(ShaderErrors, CompileErrorInTheMainFileAfterAnInclude) {
  write("main.frag", "#version 450 core\n#include \"inc/ok.glsl\"\nout vec4 o;\nvoid main() { o = nope; }\n");
  write("inc/ok.glsl", "float g() { return 1.0; }\n");
  const std::string e = errorOf({{GL_FRAGMENT_SHADER, "main.frag"}});
  EXPECT_NE(e.find("main.frag:4:"), std::string::npos) << e;
}

TEST_F(ShaderErrors, LinkErrorNamesTheProgramAndFiles) {
  write("a.vert", "#version 450 core\nvoid main() { gl_Position = vec4(0); }\n");
  write("a.frag", "#version 450 core\nin vec3 v_missing;\nout vec4 o;\nvoid main() { o = vec4(v_missing, 1); }\n");
  const std::string e = errorOf({{GL_VERTEX_SHADER, "a.vert"}, {GL_FRAGMENT_SHADER, "a.frag"}});
  EXPECT_NE(e.find("link failed in program 'Test.Broken' (a.vert a.frag)"), std::string::npos) << e;
}

TEST_F(ShaderErrors, MissingFileIsNamed) {
  const std::string e = errorOf({{GL_FRAGMENT_SHADER, "nowhere.frag"}});
  EXPECT_NE(e.find("cannot read shader file 'nowhere.frag'"), std::string::npos) << e;
}

TEST_F(ShaderErrors, AMissingUniformIsAnErrorNamingIt) {
  write("u.frag", "#version 450 core\nuniform float u_used;\nuniform float u_unused;\nout vec4 o;\nvoid main() { o = vec4(u_used); }\n");
  const gl::Program p = buildProgram("Test.Uniforms", {{GL_FRAGMENT_SHADER, "u.frag"}});
  EXPECT_GE(requireUniform(p, "u_used"), 0);
  for (const char* name : {"u_unused", "u_misspelt"}) {
    try {
      requireUniform(p, name);
      ADD_FAILURE() << name << " should be an error";
    } catch (const ShaderError& e) {
      EXPECT_EQ(std::string(e.what()), "program 'Test.Uniforms' has no active uniform '" + std::string(name) + "'");
    }
  }
}

TEST(ScopedEnv, RestoresTheValueOrItsAbsence) {
  setenv("EDELWEISS_TEST_VARIABLE", "before", 1);
  {
    ScopedEnv e("EDELWEISS_TEST_VARIABLE", "during");
    EXPECT_STREQ(std::getenv("EDELWEISS_TEST_VARIABLE"), "during");
  }
  EXPECT_STREQ(std::getenv("EDELWEISS_TEST_VARIABLE"), "before");
  unsetenv("EDELWEISS_TEST_VARIABLE");
  { ScopedEnv e("EDELWEISS_TEST_VARIABLE", "during"); }
  EXPECT_EQ(std::getenv("EDELWEISS_TEST_VARIABLE"), nullptr);
}

}  // namespace
}  // namespace ew
