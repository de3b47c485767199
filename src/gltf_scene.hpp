// glTF 2.0 scenes (.gltf with its files, or .glb) into SceneData, through tinygltf 2.7 with guards
// around it: tinygltf 2.7 crashes or reads out of bounds on some inputs (a URI naming a directory,
// a zero-length GLB buffer, deep JSON nesting, an image bufferView past its buffer) and follows
// any path a URI gives. So the file is read here, its GLB container and JSON nesting checked
// before tinygltf sees them, tinygltf reads files only through callbacks confined to the scene's
// directory, and every accessor, index, node and texture reference is checked here afterwards
// with overflow-checked arithmetic.
//
// What it reads: the default scene's node hierarchy (matrix or TRS); triangle lists, strips and
// fans, indexed (u8/u16/u32) or not; POSITION, NORMAL, TANGENT, TEXCOORD_0 in any component type
// glTF allows (sparse accessors too); flat normals when NORMAL is missing (as the glTF spec
// requires), tangents from computeTangents when TANGENT is missing; base colour, normal and
// metallic-roughness maps (PNG/JPEG through OpenImageIO, DDS through MSFT_texture_dds);
// KHR_lights_punctual point lights. Meshes whose extras name an .ewmesh ("ewmesh": "raptor.ewmesh",
// as the museum's do) load from it with MeshSource::Ewmesh: one read, with its keyframes; a
// buffer file nothing else uses is then not read at all. What it does not support (skins, morph
// targets, animations, points and lines, spot and directional lights, emission, occlusion,
// alpha modes, unknown extensions) gives one warning line each and the rest of the scene: spot
// lights become point lights, directional lights are left out, skinned and morphed meshes are
// drawn in their base form, points and lines are skipped. Samplers are ignored (the renderer
// repeats and filters every texture alike).
//
// Conversions (pure functions below, tested on their own):
// - Blinn-Phong from metallic-roughness: alpha = roughness^2, shininess = 2 / alpha^2 - 2 (the
//   exponent whose lobe matches a Beckmann/GGX one of that alpha), clamped to 1..255; specular
//   = F0 * (shininess + 8) / 8, clamped to 0..1, with F0 = mix(0.04, luminance(base colour),
//   metallic): the normalised Blinn-Phong lobe (n + 8) / (8 pi), times pi because the renderer's
//   diffuse term has no 1/pi. The base colour stays the albedo, metals included: with no
//   image-based light a metal's colour would otherwise show nowhere. A metallic-roughness texture
//   becomes a specular map of the same formula per texel, and the shininess comes from the mean
//   roughness. Explicit terms in material extras ("specular", "shininess", "specularTexture")
//   take precedence; an explicit "specular" with a map scales the map, and may exceed 1 up to
//   kMaxSpecular: a polished metal's lobe peaks at F0 (n + 8) / 8, about 8 for gold at n = 75
//   (the museum's metals are written so; their maps hold specular / that scale).
// - KHR_lights_punctual intensity (candela) is the renderer's intensity as it is, with attenuation
//   (kLightCore, 0, 1): the lighting pass then computes illuminance in lux, I / d^2, times albedo,
//   so an HDR value of 1 is a white surface lit with 1 lux. kLightCore (m^2) keeps the light
//   finite at its centre. A light with extras.attenuation [c, l, q] (the museum's) keeps that.
#pragma once
#include <filesystem>
#include <string>

#include "scene_data.hpp"

namespace ew {

enum class MeshSource {
  Ewmesh,       // meshes whose extras name an .ewmesh load from it; the others from the accessors
  GltfBuffers,  // every mesh from the glTF's accessors
};

struct GltfLoadOptions {
  MeshSource meshSource = MeshSource::Ewmesh;
  uint64_t maxFileBytes = uint64_t(1) << 30;  // for each file read: scene, buffer, image, mesh
  uint64_t maxImagePixels = uint64_t(1) << 26;  // per decoded PNG/JPEG (256 MiB as RGBA8)
  bool images = true;  // false: materials without maps, no image read (for tools and timing)
};

// Returns false with one message naming the file and what is wrong; `out` is then untouched.
bool loadGltfScene(const std::filesystem::path& path, const GltfLoadOptions& options, SceneData& out,
                   std::string& error);

inline constexpr float kLightCore = 0.01f;
// The largest specular intensity a material may ask for: F0 = 1 at the largest exponent, 255.
inline constexpr float kMaxSpecular = (255.0f + 8.0f) / 8.0f;
inline constexpr int kMaxJsonDepth = 64;

struct BlinnPhong {
  float specular = 0.0f, shininess = 1.0f;
};
BlinnPhong blinnPhongFromMetallicRoughness(glm::vec3 baseColor, float metallic, float roughness);

// The light of a file without one: white, above the bounds' centre by half their diagonal (so
// above the top), bright enough that the centre receives 3 (about what the museum's floor gets).
PointLight defaultLight(const Aabb& bounds);

}  // namespace ew
