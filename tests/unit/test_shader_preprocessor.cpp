#include <gtest/gtest.h>

#include <map>

#include "gbuffer.hpp"
#include "gl/shader.hpp"

namespace ew {
namespace {

ReadFile fakeFiles(std::map<std::string, std::string> files) {
  return [files](const std::string& p) -> std::optional<std::string> {
    auto it = files.find(p);
    if (it == files.end()) return std::nullopt;
    return it->second;
  };
}

std::string errorOf(const std::string& file, const ReadFile& read) {
  try {
    preprocessShader(file, "", read);
  } catch (const ShaderError& e) {
    return e.what();
  }
  return "";
}

TEST(ShaderPreprocessor, IncludesEachFileOnceAndKeepsLineNumbers) {
  const auto read = fakeFiles({
      {"main.frag", "#version 450 core\n#include \"a.glsl\"\n#include \"b.glsl\"\nvoid main() {}\n"},
      {"a.glsl", "#include \"b.glsl\"\nfloat a() { return b(); }\n"},
      {"b.glsl", "float b() { return 1.0; }\n"},
  });
  const PreprocessedShader s = preprocessShader("main.frag", "#define X 1\n", read);
  ASSERT_EQ(s.files, (std::vector<std::string>{"main.frag", "a.glsl", "b.glsl"}));
  EXPECT_EQ(s.text,
            "#version 450 core\n#define X 1\n#line 2 0\n"
            "#line 1 1\n#line 1 2\nfloat b() { return 1.0; }\n#line 2 1\nfloat a() { return b(); }\n#line 3 0\n"
            "#line 4 0\nvoid main() {}\n");
}

TEST(ShaderPreprocessor, ErrorsNameTheFileAndLine) {
  EXPECT_EQ(errorOf("main.frag", fakeFiles({{"main.frag", "#version 450\n\n#include \"gone.glsl\"\n"}})),
            "main.frag:3: cannot read shader file 'gone.glsl'");
  EXPECT_EQ(errorOf("main.frag", fakeFiles({{"main.frag", "#version 450\n#include <x.glsl>\n"}})),
            "main.frag:2: malformed #include, expected #include \"path\"");
  EXPECT_EQ(errorOf("main.frag", fakeFiles({{"main.frag", "void main() {}\n"}})),
            "main.frag:1: a shader must start with #version");
  EXPECT_EQ(errorOf("main.frag", fakeFiles({{"main.frag", "#version 450\n#include \"../etc/passwd\"\n"}})),
            "main.frag:2: #include path must stay inside the shader root: '../etc/passwd'");
  EXPECT_EQ(errorOf("none.frag", fakeFiles({})), "cannot read shader file 'none.frag'");
}

TEST(ShaderLog, MapsMesaAndNvidiaLinesToFiles) {
  const std::vector<std::string> files{"lighting/lighting.frag", "common/shadow.glsl"};
  EXPECT_EQ(mapShaderLog("1:12(5): error: `x' undeclared\n", files), "common/shadow.glsl:12: error: `x' undeclared\n");
  EXPECT_EQ(mapShaderLog("0(7) : error C1008: undefined variable \"y\"\n", files),
            "lighting/lighting.frag:7: error C1008: undefined variable \"y\"\n");
  EXPECT_EQ(mapShaderLog("9:1(1): error: z\n", files), "<string 9>:1: error: z\n");
  EXPECT_EQ(mapShaderLog("warning without a place\n", files), "warning without a place\n");
}

TEST(GBufferTable, DefinesFollowTheTable) {
  EXPECT_EQ(gbufferDefines(),
            "#define GBUFFER_ALBEDO_SLOT 0\n#define GBUFFER_NORMAL_SLOT 1\n#define GBUFFER_SPECULAR_SLOT 2\n");
}

}  // namespace
}  // namespace ew
