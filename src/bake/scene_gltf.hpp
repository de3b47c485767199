// The museum as a glTF 2.0 scene, written with tinygltf: one mesh per baked model (positions,
// normals, tangents, uv, indices in NAME_models.bin), shared by every node that places it, so a
// renderer can instance it; materials point at the baked DDS maps through MSFT_texture_dds; the
// room is a box seen from inside (its three primitives in NAME.bin); the point light is a
// KHR_lights_punctual light. Each model's mesh names its .ewmesh in extras.ewmesh (a path
// relative to the scene), which a renderer may load instead of the accessors.
#pragma once
#include <filesystem>

namespace ew::bake {

// Reads `layout` (assets/scene.json) and the baked NAME.ewmesh files in `models`; writes
// `out` (.gltf) and its two .bin files beside it. Throws std::runtime_error naming the file at fault.
void writeSceneGltf(const std::filesystem::path& layout, const std::filesystem::path& models, const std::filesystem::path& out);

}  // namespace ew::bake
