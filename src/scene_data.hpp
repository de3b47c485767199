// A scene on the CPU, as a loader makes it and the renderer uploads it: meshes (each a list of
// primitives with one material), materials as the Blinn-Phong terms the G-buffer takes with their
// maps, images (DDS kept block-compressed, PNG/JPEG decoded to RGBA8), instances placing meshes
// in the world, point lights and the scene's bounds. No GL here, so the loaders and their tests
// run without a context.
//
// Everything is referenced by index into SceneData's vectors, and every index is valid (the loader
// checks them): a primitive's material always exists, -1 only means "no such map".
//
// Texture orientation: uv (0, 0) is the first texel of the first row as the file stores it, for
// DDS and decoded images alike (glTF's convention: the origin at the top left). Upload rows in
// the order given and sample with the uv as it is; nothing is flipped anywhere.
#pragma once
#include <glm/glm.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dds.hpp"
#include "mesh.hpp"
#include "mesh_format.hpp"
#include "shading.hpp"

namespace ew {

struct ImageData {
  std::string name;            // what labels and messages call it (the glTF name or uri)
  std::filesystem::path path;  // the file it came from; empty when embedded (data URI, GLB)
  bool srgb = false;           // holds colour (a base colour map): sample through sRGB decoding
  std::optional<DdsImage> dds;  // block-compressed with its mip chain, as stored
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // RGBA8, rows in file order, when not DDS (no mips: make them)
};

struct MaterialData {
  std::string name;
  glm::vec4 baseColor{1.0f};  // linear RGBA; multiplies the albedo image
  float specular = 0.04f;     // Blinn-Phong intensity, 0..kMaxSpecular; multiplies the specular image
  float shininess = 32.0f;    // Blinn-Phong exponent, 1..255
  int albedoImage = -1, normalImage = -1, specularImage = -1, heightImage = -1;  // into SceneData::images
  float normalScale = 1.0f;     // glTF normalTexture.scale: scales the map's x and y
  float parallaxDepth = 0.0f;   // height map depth in uv units (0: no parallax)
  bool normalIsDxt5nm = false;  // the normal map is DXT5_NM (x in alpha, y in green)
  bool doubleSided = false;     // draw both faces (no back-face culling)
};

struct PrimitiveData {
  std::string name;
  MeshData mesh;      // from the glTF's accessors: a triangle list, counter-clockwise in front
  MappedMesh ewmesh;  // from an .ewmesh instead (mesh then empty): the mapped file, its keyframes too
  int material = 0;
  BoundingSphere bounds;  // in the mesh's own space, holding every pose
  Aabb box;               // likewise
  MeshView view() const { return ewmesh.file ? ewmesh.mesh : MeshView(mesh); }
  bool animated() const { return ewmesh.keyCount() > 0; }
};

struct MeshGroupData {
  std::string name;
  std::vector<PrimitiveData> primitives;
  // A closed room's own shell (mesh extras "roomShell": true, as the museum's room has): it casts
  // no shadow (a light inside sees all of it), and its box is the room the shadow map covers.
  bool roomShell = false;
};

struct InstanceData {
  int mesh = 0;  // into SceneData::meshes
  glm::mat4 world{1.0f};
  std::string name;
};

struct SceneData {
  std::vector<MeshGroupData> meshes;
  std::vector<MaterialData> materials;
  std::vector<ImageData> images;
  std::vector<InstanceData> instances;
  std::vector<PointLight> lights;  // at least one: a default light when the file has none
  glm::vec3 ambient{0.03f};        // the first light's extras.ambient, if it has one
  Aabb bounds;                     // of every instance in world space
  std::vector<std::string> warnings;  // one line per unsupported feature met, naming the file
};

}  // namespace ew
