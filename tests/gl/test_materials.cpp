// The geometry pass's material maps against the CPU: the normal map through the tangent frame
// (RGB and DXT5_NM, either handedness, a mirrored instance), the specular map, an sRGB albedo
// map, and parallax mapping (the original's offset and occlusion mapping, with the 30-degree
// clamp) read back through an albedo map that encodes its own uv. Every effect switched off
// gives the plain surface.
#include <glm/gtc/matrix_transform.hpp>

#include <array>
#include <limits>
#include <optional>

#include "gbuffer.hpp"
#include "gl_test.hpp"
#include "shading.hpp"

namespace ew {
namespace {

// A 2 x 2 m square on the floor plane facing +y, uv 0..1: x = -1 + 2u, z = 1 - 2v, so the
// tangent (+u) is +x and the bitangent (+v) is -z.
// With `mirrorU` the map is laid on mirrored (u = 1 - u at the same place): the tangent is -x, and
// the uv's footprint on screen has the other orientation (a negative determinant).
MeshData floorQuad(float handedness = 1.0f, bool mirrorU = false) {
  MeshData m;
  const glm::vec2 uv[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (const glm::vec2 t : uv) m.vertices.push_back({{-1 + 2 * t.x, 0, 1 - 2 * t.y}, {0, 1, 0}, {}, {mirrorU ? 1 - t.x : t.x, t.y}});
  m.indices = {0, 1, 2, 0, 2, 3};
  computeTangents(m);
  for (Vertex& v : m.vertices) v.tangent.w *= handedness;  // a map authored the other way round
  return m;
}

ImageData constantImage(glm::u8vec4 texel, int size = 4, bool srgb = false) {
  ImageData img;
  img.name = "test";
  img.width = img.height = size;
  img.srgb = srgb;
  for (int i = 0; i < size * size; ++i) img.rgba.insert(img.rgba.end(), {texel.x, texel.y, texel.z, texel.w});
  return img;
}

// A 4x4 DXT5 texture of one colour: both alpha endpoints a (all indices 0), both colour
// endpoints the RGB565 colour with green g6, so every decoder gives exactly these values.
ImageData constantDxt5(uint8_t a, uint8_t g6) {
  DdsImage d;
  d.format = BlockFormat::Dxt5;
  d.normalMap = true;
  d.width = d.height = 4;
  d.levels = 1;
  const uint16_t c = static_cast<uint16_t>(g6 << 5);
  d.data = {a, a, 0, 0, 0, 0, 0, 0, uint8_t(c & 0xff), uint8_t(c >> 8), uint8_t(c & 0xff), uint8_t(c >> 8), 0, 0, 0, 0};
  ImageData img;
  img.name = "test.dds";
  img.dds = d;
  return img;
}

// An albedo map whose red and green hold the texel's own column and row, so the albedo a pixel
// shows is the uv it was fetched at (decodeUv).
ImageData uvCodedImage(int size) {
  ImageData img = constantImage({0, 0, 0, 255}, size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      uint8_t* p = &img.rgba[(static_cast<size_t>(y) * size + x) * 4];
      p[0] = static_cast<uint8_t>(x), p[1] = static_cast<uint8_t>(y);
    }
  return img;
}
glm::vec2 decodeUv(glm::vec3 albedo) { return (glm::vec2(albedo) * 255.0f + 0.5f) / 256.0f; }

class Materials : public test::GlTest {
protected:
  static constexpr int W = 33, H = 33;  // odd: the centre pixel looks exactly at the target

  // Renders `mesh` placed by `model` with `material`, the camera `distance` away from the world
  // point `target` along `toEye`; reads the G-buffer back.
  void render(const MeshData& mesh, const glm::mat4& model, const Material& material, glm::vec3 target, glm::vec3 toEye,
              float distance, float fovDegrees = 40.0f) {
    gpuMesh.emplace(mesh, "Test.Quad");
    const DrawItem item{&*gpuMesh, model, &material};
    graph.setFrameSize(W, H);
    frame.width = W, frame.height = H;
    frame.cameraPos = target + glm::normalize(toEye) * distance;
    const glm::vec3 up = std::abs(glm::normalize(toEye).y) > 0.99f ? glm::vec3(0, 0, -1) : glm::vec3(0, 1, 0);
    frame.view = glm::lookAt(frame.cameraPos, target, up);
    frame.proj = glm::perspective(glm::radians(fovDegrees), 1.0f, 0.01f, 20.0f);
    frame.viewProj = frame.proj * frame.view;
    frame.invViewProj = glm::inverse(frame.viewProj);
    const GBufferOut g = pass.add(graph, frame, std::span(&item, 1));
    albedo = graph.readRGBA(g.albedo);
    normal = graph.readRGBA(g.normal);
    spec = graph.readRGBA(g.specular);
    depth = graph.readRGBA(g.depth);
  }
  glm::vec3 at(const std::vector<float>& buffer, int x, int y) const {
    const size_t i = (static_cast<size_t>(y) * W + x) * 4;
    return {buffer[i], buffer[i + 1], buffer[i + 2]};
  }
  // Renders q placed by model with a constant RGB normal map holding the tangent-space normal ts
  // (in 8 bits, from the floor's camera), and expects GBuffer.Normal's centre pixel to be the
  // stored texel's normal taken through the frame t, b, n.
  void expectConstantNormalMapThrough(const MeshData& q, const glm::mat4& model, glm::vec3 ts, const TangentFrame& f) {
    const glm::u8vec4 texel(glm::round((ts * 0.5f + 0.5f) * 255.0f), 255);
    const GpuTexture map(constantImage(texel), "Test.Normal");
    Material m;
    m.normalMap = &map;
    render(q, model, m, {0, 0, 0}, {0.3f, 1.0f, 0.2f}, 2.0f);
    const glm::vec3 n = decodeNormalMap(glm::vec4(texel) / 255.0f, false, 1.0f);
    const glm::vec3 expected = glm::normalize(f.t * n.x + f.b * n.y + f.n * n.z);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(at(normal, W / 2, H / 2)[c], expected[c], 2e-3f);
  }
  // The uv of the floor quad (mirrored in u with `mirroredU`) where pixel (x, y) sees it.
  glm::vec2 floorUv(int x, int y) const {
    const glm::vec3 p = floorHit(x, y);
    const float u = (p.x + 1.0f) / 2.0f;
    return {mirroredU ? 1.0f - u : u, (1.0f - p.z) / 2.0f};
  }
  // The occlusion search's layer counts the shader may take at pixel (x, y): its dFdx and dFdy are
  // differences within the pixel's 2x2 quad, so the CPU's ray length in pixels is known to a few
  // per cent; the two ends of that range, as parallaxLayers counts them.
  std::array<int, 2> layersAt(int x, int y, glm::vec3 v, float depth) const {
    const int x0 = x & ~1, y0 = y & ~1;
    const glm::vec2 dx = floorUv(x0 + 1, y0) - floorUv(x0, y0), dy = floorUv(x0, y0 + 1) - floorUv(x0, y0);
    return {parallaxLayers(v, depth, dx * 1.05f, dy * 1.05f), parallaxLayers(v, depth, dx * 0.95f, dy * 0.95f)};
  }
  // Where the ray through pixel (x, y) meets the plane y = 0 (the quad with the identity model).
  glm::vec3 floorHit(int x, int y) const {
    const glm::vec2 ndc = (glm::vec2(x, y) + 0.5f) / glm::vec2(W, H) * 2.0f - 1.0f;
    const glm::vec4 a = frame.invViewProj * glm::vec4(ndc, -1, 1), b = frame.invViewProj * glm::vec4(ndc, 1, 1);
    const glm::vec3 p = glm::vec3(a) / a.w, q = glm::vec3(b) / b.w;
    return p + (q - p) * (p.y / (p.y - q.y));
  }

  RenderGraph graph{gl::Profiler::Mode::CpuSync};
  GBufferPass pass;
  FrameInputs frame;
  std::optional<GpuMesh> gpuMesh;
  bool mirroredU = false;  // floorUv's quad: floorQuad(.., true)
  std::vector<float> albedo, normal, spec, depth;
};

TEST_F(Materials, NormalMapIsResolvedThroughTheTangentFrame) {
  const glm::vec3 ts = glm::normalize(glm::vec3(0.3f, -0.2f, 0.9f));
  const glm::u8vec4 texel(glm::round((ts * 0.5f + 0.5f) * 255.0f), 255);
  const GpuTexture rgbMap(constantImage(texel), "Test.NormalRGB");
  const GpuTexture nmMap(constantDxt5(200, 20), "Test.NormalDXT5NM");  // x = 200/255, y = 20/63
  const GpuTexture overMap(constantDxt5(255, 4), "Test.NormalDXT5NMOver");  // x = 1, y ~ -0.87: past the unit circle
  const glm::vec3 T(1, 0, 0), B(0, 0, -1), N(0, 1, 0);
  struct Case {
    const GpuTexture* map;
    bool dxt5nm;
    glm::vec4 stored;  // the texel as the sampler returns it
    float handedness;
  };
  const float g8 = (20 << 2 | 20 >> 4) / 255.0f;  // 6-bit green widened to 8 bits, as DXT decoders do
  for (const Case& c : {Case{&rgbMap, false, glm::vec4(texel) / 255.0f, 1.0f}, Case{&rgbMap, false, glm::vec4(texel) / 255.0f, -1.0f},
                        Case{&nmMap, true, glm::vec4(0, g8, 0, 200 / 255.0f), 1.0f},
                        Case{&overMap, true, glm::vec4(0, (4 << 2 | 4 >> 4) / 255.0f, 0, 1.0f), 1.0f}}) {
    Material m;
    m.normalMap = c.map;
    m.normalIsDxt5nm = c.dxt5nm;
    m.normalScale = 0.8f;
    render(floorQuad(c.handedness), glm::mat4(1.0f), m, {0, 0, 0}, {0.3f, 1.0f, 0.2f}, 2.0f);
    const glm::vec3 n = decodeNormalMap(c.stored, c.dxt5nm, 0.8f);
    ASSERT_TRUE(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z));
    const glm::vec3 expected = glm::normalize(T * n.x + c.handedness * B * n.y + N * n.z);
    ASSERT_GT(glm::length(n - glm::vec3(0, 0, 1)), 0.2f) << "the map should tilt the normal well away from N";
    for (int c2 = 0; c2 < 3; ++c2) EXPECT_NEAR(at(normal, W / 2, H / 2)[c2], expected[c2], 2e-3f) << "dxt5nm " << c.dxt5nm << " w " << c.handedness;
  }
  // Switched off: the surface's own normal.
  Material m;
  m.normalMap = &rgbMap;
  pass.settings.normalMapping = false;
  render(floorQuad(), glm::mat4(1.0f), m, {0, 0, 0}, {0.3f, 1.0f, 0.2f}, 2.0f);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(at(normal, W / 2, H / 2)[c], N[c], 1e-3f);
}

// Tangents that lean towards the normal (as interpolation across a curved mesh leaves them): the
// shader makes the tangent square to the normal first, as tangentFrame does, so the resolved
// normal is the map's normal in that orthonormal frame.
TEST_F(Materials, ALeaningTangentIsMadeSquareToTheNormal) {
  MeshData q = floorQuad();
  const glm::vec4 leaning(glm::normalize(glm::vec3(q.vertices[0].tangent) + glm::vec3(0, 0.6f, 0)), q.vertices[0].tangent.w);
  for (Vertex& v : q.vertices) v.tangent = leaning;
  const TangentFrame f = tangentFrame({0, 1, 0}, leaning);
  ASSERT_NEAR(glm::dot(f.t, f.n), 0.0f, 1e-6f);
  expectConstantNormalMapThrough(q, glm::mat4(1.0f), glm::normalize(glm::vec3(0.5f, -0.3f, 0.8f)), f);
}

// A mirrored instance (x -> -x) with its winding reversed so it still faces the camera: the
// bitangent must stay the mirrored image of the original, not flip with the cross product.
TEST_F(Materials, NormalMapOnAMirroredInstance) {
  MeshData q = floorQuad();
  std::swap(q.indices[1], q.indices[2]);
  std::swap(q.indices[4], q.indices[5]);
  const glm::mat4 mirror = glm::scale(glm::mat4(1.0f), glm::vec3(-1, 1, 1));
  const TangentFrame images{{-1, 0, 0}, {0, 0, -1}, {0, 1, 0}};  // the mirror's images of the quad's frame
  expectConstantNormalMapThrough(q, mirror, glm::normalize(glm::vec3(0.3f, -0.4f, 0.85f)), images);
}

// Also for a metal's intensity above 1 (the museum's gold: 8.1), which GBuffer.Specular's half
// floats hold unclamped, with the exponent exact.
TEST_F(Materials, SpecularMapScalesTheSpecularTerm) {
  const GpuTexture map(constantImage({128, 128, 128, 255}), "Test.Specular");
  Material m;
  m.specularMap = &map;
  m.shininess = 75.0f;
  for (const float intensity : {0.8f, 8.1f})
    for (const bool on : {true, false}) {
      m.specular = intensity;
      pass.settings.specularMapping = on;
      render(floorQuad(), glm::mat4(1.0f), m, {0, 0, 0}, {0, 1, 0.1f}, 2.0f);
      const float expected = on ? intensity * 128.0f / 255.0f : intensity;
      EXPECT_NEAR(at(spec, W / 2, H / 2).x, expected, 1e-3f * expected) << intensity << (on ? " with" : " without") << " the map";
      EXPECT_EQ(at(spec, W / 2, H / 2).y, 75.0f);
    }
}

// Colour maps are sRGB-encoded and decoded by the sampler. llvmpipe's decode approximates the
// curve (up to 2% off), so the bound here is 2.5% and one step of the 10-bit G-buffer.
TEST_F(Materials, AlbedoMapIsDecodedFromSrgb) {
  const GpuTexture map(constantImage({188, 120, 40, 255}, 4, true), "Test.Albedo");
  Material m;
  m.albedo = {0.9f, 0.8f, 1.0f};
  m.albedoMap = &map;
  render(floorQuad(), glm::mat4(1.0f), m, {0, 0, 0}, {0, 1, 0.1f}, 2.0f);
  const glm::vec3 expected = m.albedo * glm::vec3(srgbDecode(188 / 255.0f), srgbDecode(120 / 255.0f), srgbDecode(40 / 255.0f));
  for (int c = 0; c < 3; ++c) EXPECT_TRUE(test::near(at(albedo, W / 2, H / 2)[c], expected[c], 0.025f, 1.01f / 1023.0f)) << "channel " << c;
}

// Parallax read back through the albedo: a 256x256 map whose red and green hold the texel's own
// column and row, so the albedo a pixel shows is the uv it was fetched at; the height map is a
// ramp along u, an affine function that bilinear filtering reproduces exactly, so the CPU knows
// the height field everywhere. The camera looks closely (magnified: level 0 only) at the middle
// of the square from several elevations and azimuths, including ones below 30 degrees.
TEST_F(Materials, ParallaxShiftsTheUvAsTheCpuSays) {
  const ImageData uvImage = uvCodedImage(256);
  ImageData heightImage = constantImage({0, 0, 0, 0}, 256);
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) heightImage.rgba[(static_cast<size_t>(y) * 256 + x) * 4 + 3] = static_cast<uint8_t>(x);
  const GpuTexture uvMap(uvImage, "Test.UvAlbedo"), heightMap(heightImage, "Test.Height");
  Material m;
  m.albedo = glm::vec3(1.0f);
  m.albedoMap = &uvMap;
  m.heightMap = &heightMap;
  m.parallaxDepth = 0.08f;
  // The maps' values as functions of uv: texel k holds k / 255 at uv (k + 0.5) / 256.
  const auto below = [](glm::vec2 uv) { return 1.0f - (256.0f * uv.x - 0.5f) / 255.0f; };
  int checked = 0, clamped = 0;
  for (const ParallaxMode mode : {ParallaxMode::Offset, ParallaxMode::Occlusion, ParallaxMode::Off}) {
    pass.settings.parallax = mode;
    for (const float elevation : {70.0f, 45.0f, 31.0f, 20.0f, 12.0f})
      for (const float azimuth : {0.0f, 135.0f, 250.0f}) {
        const float e = glm::radians(elevation), a = glm::radians(azimuth);
        // Tangent space (u, v, n) to world: u = +x, v = -z, n = +y.
        const glm::vec3 toEye(std::cos(e) * std::cos(a), std::sin(e), -std::cos(e) * std::sin(a));
        render(floorQuad(), glm::mat4(1.0f), m, {0, 0, 0}, toEye, 0.6f, 6.0f);
        for (int y = 4; y < H; y += 12)
          for (int x = 4; x < W; x += 12) {
            const glm::vec3 p = floorHit(x, y);
            const glm::vec2 uv((p.x + 1.0f) / 2.0f, (1.0f - p.z) / 2.0f);
            const glm::vec3 V = glm::normalize(frame.cameraPos - p), v(V.x, -V.z, V.y);
            const glm::vec2 expected = mode == ParallaxMode::Off      ? uv
                                       : mode == ParallaxMode::Offset ? parallaxOffset(uv, v, m.parallaxDepth, below)
                                                                      : parallaxOcclusion(uv, v, m.parallaxDepth, below, layersAt(x, y, v, m.parallaxDepth)[0]);
            const glm::vec2 got = decodeUv(at(albedo, x, y));
            ASSERT_NEAR(got.x, expected.x, 1.5e-3f) << parallaxModeName(mode) << " at " << elevation << "/" << azimuth << " pixel " << x << "," << y;
            ASSERT_NEAR(got.y, expected.y, 1.5e-3f) << parallaxModeName(mode) << " at " << elevation << "/" << azimuth << " pixel " << x << "," << y;
            if (mode != ParallaxMode::Off) EXPECT_GT(glm::distance(expected, uv), 0.01f) << "the shift should be visible";
            clamped += v.z < 0.5f;
            ++checked;
          }
      }
  }
  EXPECT_EQ(checked, 3 * 5 * 3 * 9);
  EXPECT_GT(clamped, 50) << "some views should lie below 30 degrees, where the clamp holds";
}

// The search takes a layer per pixel the ray spans on screen, not the angle's 8 to 20, where the
// map is minified and the ray short on screen, and the angle's count where the ray is longer (the
// camera close). The height field is thin walls, one texel wide every 8 on a deep floor, in one
// DXT5 level (exact: two alpha values; no mip to blur the walls): where the ray crosses a wall, a
// layer that lands on it stops the search there, and layers further apart step over it, so the uv
// tells the layer count. The map is laid both ways round: mirrored in u, the uv's footprint on
// screen has a negative determinant. Near the tents' edges the GPU's 8-bit filter weights may tip
// a step either way, so most pixels (9 in 10: 93% do, 85% with one layer fewer), not all, must agree.
TEST_F(Materials, TheOcclusionSearchTakesALayerPerPixelOfTheRay) {
  constexpr int size = 256, period = 8;
  DdsImage walls;
  walls.format = BlockFormat::Dxt5;
  walls.width = walls.height = size;
  walls.levels = 1;
  for (int by = 0; by < size / 4; ++by)
    for (int bx = 0; bx < size / 4; ++bx) {
      uint64_t indices = 0;  // 3 bits a texel: 0 = alpha0 (255, a wall), 1 = alpha1 (0)
      for (int t = 0; t < 16; ++t) indices |= uint64_t((bx * 4 + t % 4) % period == 0 ? 0 : 1) << (3 * t);
      walls.data.push_back(255), walls.data.push_back(0);
      for (int i = 0; i < 6; ++i) walls.data.push_back(static_cast<uint8_t>(indices >> (8 * i)));
      for (int i = 0; i < 8; ++i) walls.data.push_back(0);
    }
  ImageData heightImage;
  heightImage.name = "walls.dds";
  heightImage.dds = walls;
  const ImageData uvImage = uvCodedImage(size);
  const GpuTexture uvMap(uvImage, "Test.UvAlbedo"), heightMap(heightImage, "Test.Walls");
  Material m;
  m.albedo = glm::vec3(1.0f);
  m.albedoMap = &uvMap;
  m.heightMap = &heightMap;
  m.parallaxDepth = 0.1f;
  const auto wall = [](int k) { return ((k % size) + size) % size % period == 0 ? 1.0f : 0.0f; };
  const auto below = [&](glm::vec2 uv) {
    const float t = size * uv.x - 0.5f, k = std::floor(t);
    return 1.0f - glm::mix(wall(static_cast<int>(k)), wall(static_cast<int>(k) + 1), t - k);
  };
  pass.settings.parallax = ParallaxMode::Occlusion;
  for (const bool mirror : {false, true})
    for (const bool close : {false, true}) {
      mirroredU = mirror;
      int checked = 0, agree = 0, angleWouldAgree = 0;
      for (const float elevation : {60.0f, 45.0f, 35.0f})
        for (const float azimuth : {10.0f, 170.0f, 200.0f}) {
          const float e = glm::radians(elevation), a = glm::radians(azimuth);
          const glm::vec3 toEye(std::cos(e) * std::cos(a), std::sin(e), -std::cos(e) * std::sin(a));
          render(floorQuad(1.0f, mirror), glm::mat4(1.0f), m, {0, 0, 0}, toEye, close ? 0.6f : 2.5f, close ? 10.0f : 30.0f);
          for (int y = 2; y < H; y += 3)
            for (int x = 2; x < W; x += 3) {
              const glm::vec2 uv = floorUv(x, y);
              if (uv.x < 0.1f || uv.x > 0.9f || uv.y < 0.1f || uv.y > 0.9f) continue;
              // The eye in tangent space: T = +x (-x mirrored), B = -z, N = +y.
              const glm::vec3 V = glm::normalize(frame.cameraPos - floorHit(x, y)), v(mirror ? -V.x : V.x, -V.z, V.y);
              const std::array<int, 2> layers = layersAt(x, y, v, m.parallaxDepth);
              const glm::vec2 got = decodeUv(at(albedo, x, y));
              bool ok = false;
              for (const int n : layers) ok = ok || glm::distance(got, parallaxOcclusion(uv, v, m.parallaxDepth, below, n)) < 6e-3f;
              const int byAngle = static_cast<int>(glm::mix(32.0f, 8.0f, clampViewAngle(v).z));
              if (close)
                ASSERT_EQ(layers[0], byAngle) << "the ray should span more pixels than the angle's layers here";
              else
                ASSERT_LT(layers[1], byAngle) << "the ray should span fewer pixels than the angle's layers here";
              agree += ok;
              angleWouldAgree += glm::distance(got, parallaxOcclusion(uv, v, m.parallaxDepth, below, byAngle)) < 6e-3f;
              ++checked;
            }
        }
      SCOPED_TRACE(std::string(mirror ? "mirrored" : "plain") + (close ? ", close" : ", far"));
      ASSERT_GT(checked, 200);
      EXPECT_GT(agree, checked * 90 / 100) << "the GPU's uv should be the CPU's for the footprint's layers";
      if (!close) EXPECT_LT(angleWouldAgree, checked / 2) << "the angle's layer count should give another uv on many pixels";
    }
  mirroredU = false;
}

// The clamp bounds the shift: at 12 degrees it is the shift at 30 degrees, not the 2.7 times
// larger one the raw view would give; occlusion mapping, exact on this affine height field, puts
// the uv where the view ray meets the (clamped-angle) surface.
TEST(Parallax, ClampAndOcclusionOnTheCpu) {
  const auto below = [](glm::vec2) { return 0.5f; };
  const glm::vec3 grazing(std::cos(glm::radians(12.0f)), 0, std::sin(glm::radians(12.0f)));
  const glm::vec2 shift = parallaxOffset({0.5f, 0.5f}, grazing, 0.1f, below) - glm::vec2(0.5f);
  EXPECT_NEAR(shift.x, -0.05f / std::tan(glm::radians(30.0f)), 1e-5f);
  EXPECT_NEAR(shift.y, 0.0f, 1e-6f);
  // A ramp: below(u) = u. The ray from uv 0.5 along -x at 45 degrees meets it where
  // 0.1 * below(u) = 0.5 - u, at u = 0.5 / 1.1.
  const glm::vec3 v45(std::cos(glm::radians(45.0f)), 0, std::sin(glm::radians(45.0f)));
  const auto ramp = [](glm::vec2 uv) { return uv.x; };
  EXPECT_NEAR(parallaxOcclusion({0.5f, 0.5f}, v45, 0.1f, ramp, 8).x, 0.5f / 1.1f, 1e-5f);
  EXPECT_NEAR(parallaxOffset({0.5f, 0.5f}, v45, 0.1f, ramp).x, 0.45f, 1e-5f) << "the original's one-step guess";
  // The ray in pixels: uv (0.05, 0.04) with 0.01 uv per pixel along x and 0.02 along y is (5, 2).
  EXPECT_NEAR(rayPixels({0.05f, 0.04f}, {0.01f, 0.0f}, {0.0f, 0.02f}), std::sqrt(29.0f), 1e-5f);
  EXPECT_NEAR(rayPixels({0.05f, 0.04f}, {0.0f, 0.01f}, {0.02f, 0.0f}), std::sqrt(4.0f * 4.0f + 2.5f * 2.5f), 1e-5f);
  // Layers: one a pixel (45 degrees, depth 0.1: a ray of 0.1 uv, 9.5 pixels at 0.0105 uv each), the
  // angle's count where the ray is longer, 4 where it is shorter or no footprint is known.
  EXPECT_EQ(parallaxLayers(v45, 0.1f, {0.0105f, 0}, {0, 0.0105f}), 10);
  EXPECT_EQ(parallaxLayers(v45, 0.1f, {0.001f, 0}, {0, 0.001f}), static_cast<int>(glm::mix(32.0f, 8.0f, v45.z)));
  EXPECT_EQ(parallaxLayers(v45, 0.1f, {0.1f, 0}, {0, 0.1f}), 4);
  EXPECT_EQ(parallaxLayers(grazing, 0.1f, {0, 0}, {0, 0}), 20) << "no footprint: the clamped angle's 20";
  // A footprint that is not finite (helper pixels' uv extrapolated without bound): the angle's
  // count, as without one, never a NaN through the int conversion.
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(rayPixels({0.05f, 0.0f}, {inf, 0}, {0, 0.01f}), 1e9f);
  EXPECT_EQ(rayPixels({0.05f, 0.04f}, {nan, 0}, {0, 0.01f}), 1e9f);
  EXPECT_EQ(parallaxLayers(v45, 0.1f, {inf, 0}, {0, 0.01f}), static_cast<int>(glm::mix(32.0f, 8.0f, v45.z)));
  EXPECT_EQ(parallaxLayers(v45, 0.1f, {0.01f, 0}, {0, nan}), static_cast<int>(glm::mix(32.0f, 8.0f, v45.z)));
}

}  // namespace
}  // namespace ew
