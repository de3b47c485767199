#include "scene_gltf.hpp"

#include <tiny_gltf.h>

#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include <cstring>
#include <map>
#include <stdexcept>

#include "json_file.hpp"
#include "mesh_format.hpp"

namespace ew::bake {

namespace {
using nlohmann::json;

struct Writer {
  tinygltf::Model model;
  int view(const void* data, size_t bytes, int target, int buffer) {
    auto& b = model.buffers[static_cast<size_t>(buffer)].data;
    while (b.size() % 4) b.push_back(0);
    tinygltf::BufferView v;
    v.buffer = buffer;
    v.byteOffset = b.size();
    v.byteLength = bytes;
    v.target = target;
    b.insert(b.end(), static_cast<const unsigned char*>(data), static_cast<const unsigned char*>(data) + bytes);
    model.bufferViews.push_back(v);
    return static_cast<int>(model.bufferViews.size() - 1);
  }

  int accessor(int bufferView, size_t offset, size_t count, int componentType, int type, size_t stride = 0) {
    tinygltf::Accessor a;
    a.bufferView = bufferView;
    a.byteOffset = offset;
    a.count = count;
    a.componentType = componentType;
    a.type = type;
    if (stride) model.bufferViews[static_cast<size_t>(bufferView)].byteStride = stride;
    model.accessors.push_back(a);
    return static_cast<int>(model.accessors.size() - 1);
  }

  int texture(const std::string& uri) {
    tinygltf::Image img;
    img.uri = uri;
    img.mimeType = "image/vnd-ms.dds";
    model.images.push_back(img);
    tinygltf::Texture t;
    t.extensions["MSFT_texture_dds"] = tinygltf::Value(tinygltf::Value::Object{{"source", tinygltf::Value(static_cast<int>(model.images.size() - 1))}});
    model.textures.push_back(t);
    return static_cast<int>(model.textures.size() - 1);
  }

  tinygltf::Primitive primitive(const MeshData& m, int material, int buffer) {
    const int vv = view(m.vertices.data(), m.vertices.size() * sizeof(Vertex), TINYGLTF_TARGET_ARRAY_BUFFER, buffer);
    const int iv = view(m.indices.data(), m.indices.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, buffer);
    tinygltf::Primitive p;
    p.mode = TINYGLTF_MODE_TRIANGLES;
    p.material = material;
    const int pos = accessor(vv, offsetof(Vertex, position), m.vertices.size(), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, sizeof(Vertex));
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const Vertex& v : m.vertices) lo = glm::min(lo, v.position), hi = glm::max(hi, v.position);
    model.accessors[static_cast<size_t>(pos)].minValues = {lo.x, lo.y, lo.z};
    model.accessors[static_cast<size_t>(pos)].maxValues = {hi.x, hi.y, hi.z};
    p.attributes["POSITION"] = pos;
    p.attributes["NORMAL"] = accessor(vv, offsetof(Vertex, normal), m.vertices.size(), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3);
    p.attributes["TANGENT"] = accessor(vv, offsetof(Vertex, tangent), m.vertices.size(), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4);
    p.attributes["TEXCOORD_0"] = accessor(vv, offsetof(Vertex, uv), m.vertices.size(), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2);
    p.indices = accessor(iv, 0, m.indices.size(), TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR);
    return p;
  }

  int mesh(const std::string& name, std::vector<tinygltf::Primitive> primitives) {
    tinygltf::Mesh mesh;
    mesh.name = name;
    mesh.primitives = std::move(primitives);
    model.meshes.push_back(mesh);
    return static_cast<int>(model.meshes.size() - 1);
  }
};

// glTF wants unit normals and tangents with w = +-1 exactly; ours are, this makes sure.
void tidy(MeshData& m) {
  for (Vertex& v : m.vertices) {
    v.normal = glm::normalize(v.normal);
    v.tangent = glm::vec4(glm::normalize(glm::vec3(v.tangent)), v.tangent.w < 0 ? -1.0f : 1.0f);
  }
}
}  // namespace

void writeSceneGltf(const std::filesystem::path& layoutPath, const std::filesystem::path& models, const std::filesystem::path& out) {
  const json layout = readJson(layoutPath);
  const std::string where = layoutPath.string();
  Writer w;
  w.model.asset.version = "2.0";
  w.model.asset.generator = "edelweiss-bake";
  // The room in one buffer, the models (which a renderer may load from their .ewmesh files
  // instead) in another, so that one need not read the models' vertices to get the room's.
  w.model.buffers.resize(2);
  w.model.buffers[0].uri = out.stem().string() + ".bin";
  w.model.buffers[1].uri = out.stem().string() + "_models.bin";
  w.model.extensionsUsed = {"KHR_lights_punctual", "MSFT_texture_dds"};
  tinygltf::Scene scene;
  scene.name = "museum";

  // The room: floor, walls and ceiling as three primitives of one mesh, each with its tiling
  // material; uv in metres divided by the material's period, so one texture square is one period.
  const json room = layout.at("room");
  const glm::vec3 lo = vec3Of(room.at("min"), where + ".room.min"), hi = vec3Of(room.at("max"), where + ".room.max");
  {
    const MeshData box = makeBox((hi - lo) * 0.5f, true);  // faces: +x, -x, +y (ceiling), -y (floor), +z, -z
    std::vector<tinygltf::Primitive> primitives;
    for (const char* part : {"floor", "walls", "ceiling"}) {
      const std::filesystem::path recipe = layoutPath.parent_path() / room.at(part).get<std::string>();
      const json r = readJson(recipe);
      if (!r.contains("period") || !r.contains("name")) throw std::runtime_error(recipe.string() + ": needs name and period");
      const std::string name = r["name"].get<std::string>();
      const glm::vec2 period(r["period"][0].get<float>(), r["period"][1].get<float>());
      const std::vector<int> faces = std::string(part) == "floor" ? std::vector<int>{3}
                                     : std::string(part) == "ceiling" ? std::vector<int>{2} : std::vector<int>{0, 1, 4, 5};
      MeshData piece;
      for (int f : faces) {
        const auto base = static_cast<uint32_t>(piece.vertices.size());
        for (int k = 0; k < 4; ++k) {
          Vertex v = box.vertices[static_cast<size_t>(f * 4 + k)];
          v.position += (lo + hi) * 0.5f;
          v.uv /= period;
          piece.vertices.push_back(v);
        }
        for (int k = 0; k < 6; ++k) piece.indices.push_back(base + box.indices[static_cast<size_t>(f * 6 + k)] - static_cast<uint32_t>(f * 4));
      }
      tidy(piece);
      tinygltf::Material mat;
      mat.name = name;
      mat.pbrMetallicRoughness.baseColorTexture.index = w.texture(name + "_albedo.dds");
      mat.pbrMetallicRoughness.metallicFactor = 0.0;
      mat.normalTexture.index = w.texture(name + "_normal.dds");
      mat.extras = tinygltf::Value(tinygltf::Value::Object{
          {"specularTexture", tinygltf::Value(w.texture(name + "_specular.dds"))},
          {"heightTexture", tinygltf::Value(w.texture(name + "_height.dds"))},
          {"parallaxDepth", tinygltf::Value(r.value("depth", 0.0) / period.x)},  // in uv units
          {"shininess", tinygltf::Value(r.value("shininess", 16.0))}});
      w.model.materials.push_back(mat);
      primitives.push_back(w.primitive(piece, static_cast<int>(w.model.materials.size() - 1), 0));
    }
    tinygltf::Node node;
    node.name = "room";
    node.mesh = w.mesh("room", std::move(primitives));
    // A closed room: it shadows nothing of itself from a light inside, and bounds the shadow map.
    w.model.meshes[static_cast<size_t>(node.mesh)].extras = tinygltf::Value(tinygltf::Value::Object{{"roomShell", tinygltf::Value(true)}});
    w.model.nodes.push_back(node);
    scene.nodes.push_back(0);
  }

  // One mesh and material per model, shared by its instances.
  std::map<std::string, int> meshOf;
  const auto meshFor = [&](const std::string& name) {
    if (auto it = meshOf.find(name); it != meshOf.end()) return it->second;
    MeshFile f;
    std::string error;
    if (!loadMeshFile(models / (name + ".ewmesh"), f, error)) throw std::runtime_error(error);
    tidy(f.mesh);
    tinygltf::Material mat;
    mat.name = name;
    mat.pbrMetallicRoughness.baseColorTexture.index = w.texture(name + "_albedo.dds");
    mat.pbrMetallicRoughness.metallicFactor = 0.0;
    mat.normalTexture.index = w.texture(name + "_normal.dds");
    // glTF has no slot for a Blinn-Phong specular map and exponent; the renderer finds them here.
    // The exponent is the bake's (NAME.bake.json): the mean of the model's materials'; the
    // intensity is the map times the bake's specularScale (metals peak above 1).
    const json figures = readJson(models / (name + ".bake.json"));
    mat.extras = tinygltf::Value(tinygltf::Value::Object{{"specularTexture", tinygltf::Value(w.texture(name + "_specular.dds"))},
                                                         {"specular", tinygltf::Value(figures.value("specularScale", 1.0))},
                                                         {"shininess", tinygltf::Value(figures.value("shininess", 32.0))}});
    w.model.materials.push_back(mat);
    const int mesh = w.mesh(name, {w.primitive(f.mesh, static_cast<int>(w.model.materials.size() - 1), 1)});
    // The renderer loads this mesh from its .ewmesh (one read, with the keyframes glTF has no
    // place for) instead of the accessors; the path is relative to the scene, as a URI is.
    const std::string ewmesh = std::filesystem::relative(models / (name + ".ewmesh"), out.parent_path()).generic_string();
    w.model.meshes[static_cast<size_t>(mesh)].extras = tinygltf::Value(tinygltf::Value::Object{{"ewmesh", tinygltf::Value(ewmesh)}});
    meshOf[name] = mesh;
    return mesh;
  };
  std::map<std::string, int> count;
  size_t index = 0;
  for (const json& inst : layout.at("instances")) {
    const std::string at = where + ".instances[" + std::to_string(index++) + "]";
    const std::string name = inst.at("model").get<std::string>();
    const glm::vec3 p = vec3Of(inst.at("position"), at + ".position");
    float yaw = inst.value("yaw", 0.0f);
    if (inst.contains("face")) {  // models face +Z: turn +Z towards the point
      const glm::vec3 d = vec3Of(inst["face"], at + ".face") - p;
      yaw = glm::degrees(std::atan2(d.x, d.z));
    }
    tinygltf::Node node;
    node.name = name + "." + std::to_string(++count[name]);
    node.mesh = meshFor(name);
    node.translation = {p.x, p.y, p.z};
    const glm::quat q = glm::angleAxis(glm::radians(yaw), glm::vec3(0, 1, 0));
    node.rotation = {q.x, q.y, q.z, q.w};
    if (inst.contains("scale")) {
      const glm::vec3 s = vec3Of(inst["scale"], at + ".scale");
      node.scale = {s.x, s.y, s.z};
    }
    w.model.nodes.push_back(node);
    scene.nodes.push_back(static_cast<int>(w.model.nodes.size() - 1));
  }

  // The light.
  const json light = layout.at("light");
  tinygltf::Light l;
  l.name = "light";
  l.type = "point";
  const glm::vec3 col = vec3Of(light.at("color"), where + ".light.color");
  l.color = {col.x, col.y, col.z};
  l.intensity = light.value("intensity", 1.0);
  const glm::vec3 att = vec3Of(light.value("attenuation", json::array({1, 0, 0})), where + ".light.attenuation");
  const glm::vec3 amb = vec3Of(light.value("ambient", json::array({0.03, 0.03, 0.03})), where + ".light.ambient");
  const auto triple = [](glm::vec3 v) { return tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(v.x), tinygltf::Value(v.y), tinygltf::Value(v.z)}); };
  l.extras = tinygltf::Value(tinygltf::Value::Object{{"attenuation", triple(att)}, {"ambient", triple(amb)}});
  w.model.lights.push_back(l);
  tinygltf::Node lightNode;
  lightNode.name = "light";
  const glm::vec3 lp = vec3Of(light.at("position"), where + ".light.position");
  lightNode.translation = {lp.x, lp.y, lp.z};
  lightNode.extensions["KHR_lights_punctual"] = tinygltf::Value(tinygltf::Value::Object{{"light", tinygltf::Value(0)}});
  w.model.nodes.push_back(lightNode);
  scene.nodes.push_back(static_cast<int>(w.model.nodes.size() - 1));

  w.model.scenes.push_back(scene);
  w.model.defaultScene = 0;

  // Written into a scratch directory and moved into place, so a failure leaves nothing half-written.
  const std::filesystem::path scratch = out.parent_path() / ("." + out.stem().string() + ".partial");
  std::filesystem::create_directories(scratch);
  tinygltf::TinyGLTF gltf;
  gltf.SetImageWriter(nullptr, nullptr);  // the images are the baked DDS files, already there
  if (!gltf.WriteGltfSceneToFile(&w.model, (scratch / out.filename()).string(), false, false, true, false))
    throw std::runtime_error(out.string() + ": tinygltf could not write the scene");
  for (const tinygltf::Buffer& b : w.model.buffers) std::filesystem::rename(scratch / b.uri, out.parent_path() / b.uri);
  std::filesystem::rename(scratch / out.filename(), out);
  std::filesystem::remove_all(scratch);
}

}  // namespace ew::bake
