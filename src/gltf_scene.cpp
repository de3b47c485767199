#include "gltf_scene.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <tiny_gltf.h>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

#include <climits>
#include <cstddef>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include "file_io.hpp"

namespace ew {

namespace fs = std::filesystem;

BlinnPhong blinnPhongFromMetallicRoughness(glm::vec3 baseColor, float metallic, float roughness) {
  metallic = glm::clamp(metallic, 0.0f, 1.0f);
  roughness = glm::clamp(roughness, 0.0f, 1.0f);
  const float alpha = std::max(roughness * roughness, 1e-3f);
  const float shininess = glm::clamp(2.0f / (alpha * alpha) - 2.0f, 1.0f, 255.0f);
  const float f0 = glm::mix(0.04f, luminance(baseColor), metallic);
  return {glm::clamp(f0 * (shininess + 8.0f) / 8.0f, 0.0f, 1.0f), shininess};
}

PointLight defaultLight(const Aabb& bounds) {
  const glm::vec3 centre = (bounds.min + bounds.max) * 0.5f;
  const float d = 0.5f * glm::distance(bounds.min, bounds.max);
  PointLight l;
  l.position = centre + glm::vec3(0.0f, d, 0.0f);
  l.color = glm::vec3(1.0f);
  l.intensity = 3.0f * (d * d + kLightCore);
  l.attenuation = {kLightCore, 0.0f, 1.0f};
  return l;
}

namespace {

using nlohmann::json;

// Thrown inside the loader with what is wrong; loadGltfScene prefixes the file's name.
struct Bad : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string num(uint64_t n) { return std::to_string(n); }

// a * b + c, false on overflow.
bool mulAdd(uint64_t a, uint64_t b, uint64_t c, uint64_t& out) {
  uint64_t m = 0;
  return !__builtin_mul_overflow(a, b, &m) && !__builtin_add_overflow(m, c, &out);
}

uint32_t le32(const uint8_t* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

bool finite(std::span<const float> values) {
  for (float f : values)
    if (!std::isfinite(f)) return false;
  return true;
}

// The deepest nesting of arrays and objects, counted only up to limit + 1. tinygltf 2.7 recurses
// once per level when it converts extras and extensions, so a deep file would overflow its stack.
int jsonDepth(std::string_view s, int limit) {
  int depth = 0, deepest = 0;
  bool inString = false;
  for (size_t i = 0; i < s.size() && deepest <= limit; ++i) {
    const char c = s[i];
    if (inString) {
      if (c == '\\') ++i;
      else if (c == '"') inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

// The GLB container (glTF 2.0 spec, "Binary glTF Layout"), checked before tinygltf reads it.
struct Glb {
  std::string_view json;
  uint64_t binBytes = 0;  // 0: no BIN chunk
};

Glb splitGlb(std::span<const uint8_t> b) {
  if (b.size() < 12) throw Bad("truncated GLB header (" + num(b.size()) + " bytes)");
  if (le32(b.data() + 4) != 2) throw Bad("GLB version " + num(le32(b.data() + 4)) + ", expected 2");
  const uint64_t length = le32(b.data() + 8);
  if (length != b.size())
    throw Bad("the GLB header says " + num(length) + " bytes, the file has " + num(b.size()) +
              (b.size() < length ? " (truncated)" : ""));
  if (b.size() < 20) throw Bad("truncated GLB: no JSON chunk");
  const uint64_t jsonBytes = le32(b.data() + 12);
  if (le32(b.data() + 16) != 0x4E4F534Au) throw Bad("the GLB's first chunk is not JSON");
  if (jsonBytes == 0 || 20 + jsonBytes > length)
    throw Bad("the GLB's JSON chunk (" + num(jsonBytes) + " bytes) does not fit in the file");
  Glb g;
  g.json = {reinterpret_cast<const char*>(b.data() + 20), static_cast<size_t>(jsonBytes)};
  const uint64_t rest = length - 20 - jsonBytes;
  if (rest == 0) return g;
  if (rest < 8) throw Bad("truncated GLB: " + num(rest) + " bytes after the JSON chunk");
  const uint8_t* bin = b.data() + 20 + jsonBytes;
  g.binBytes = le32(bin);
  if (le32(bin + 4) != 0x004E4942u) throw Bad("the GLB's second chunk is not BIN");
  if (g.binBytes == 0) throw Bad("the GLB's BIN chunk is empty");
  if (g.binBytes > rest - 8) throw Bad("the GLB's BIN chunk (" + num(g.binBytes) + " bytes) runs past the end of the file");
  if (g.binBytes % 4) throw Bad("the GLB's BIN chunk length " + num(g.binBytes) + " is not a multiple of 4");
  return g;
}

// Percent-decoding as tinygltf does it (dlib::urldecode, '+' included), so the paths checked
// here are the ones it asks for.
std::string decodeUri(const std::string& uri, const std::string& what) {
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '+') {
      out += ' ';
    } else if (uri[i] == '%') {
      if (i + 2 >= uri.size() || !std::isxdigit(static_cast<unsigned char>(uri[i + 1])) ||
          !std::isxdigit(static_cast<unsigned char>(uri[i + 2])))
        throw Bad(what + " uri '" + uri + "' has a bad percent escape");
      out += static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

bool isDataUri(const std::string& uri) { return uri.rfind("data:", 0) == 0; }

std::string str(const tinygltf::Value& v) { return v.IsString() ? v.Get<std::string>() : std::string(); }

const tinygltf::Value* member(const tinygltf::Value& v, const char* key) {
  return v.IsObject() && v.Has(key) ? &v.Get(key) : nullptr;
}

float component(const uint8_t* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0f, -1.0f) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? *p / 255.0f : *p;
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0f, -1.0f) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0f : v;
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

uint32_t indexAt(const uint8_t* p, int type) {
  if (type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) return *p;
  if (type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
    uint16_t v;
    std::memcpy(&v, p, 2);
    return v;
  }
  return le32(p);
}

bool isIndexType(int t) {
  return t == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE || t == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
         t == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
}

const std::set<std::string> kSupportedExtensions = {"KHR_lights_punctual", "MSFT_texture_dds", "KHR_mesh_quantization"};

class Loader {
public:
  Loader(const fs::path& path, const GltfLoadOptions& options) : path_(path), options_(options) {}

  SceneData load() {
    std::error_code ec;
    dir_ = fs::canonical(path_.parent_path().empty() ? fs::path(".") : path_.parent_path(), ec);
    if (ec) throw Bad("cannot resolve its directory (" + ec.message() + ")");
    std::vector<uint8_t> bytes;
    checkSize(path_, "the scene");
    if (std::string error; !readFile(path_, bytes, error)) throw Bad(error.substr(error.find(": ") + 2));
    const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
    Glb glb;
    if (binary) glb = splitGlb(bytes);
    else glb.json = {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
    if (glb.json.size() > UINT_MAX) throw Bad("its JSON is over 4 GiB");
    if (jsonDepth(glb.json, kMaxJsonDepth) > kMaxJsonDepth)
      throw Bad("JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    precheck(glb, binary);
    parse(bytes, glb, binary);

    readNodes();
    readMeshes();
    readBoundsAndLights();
    for (const std::string& e : model_.extensionsUsed) noteExtension(e);
    if (!model_.animations.empty()) warnOnce("animations", "animations are not supported (drawn unanimated)");
    scene_.warnings = std::move(warnings_);
    return std::move(scene_);
  }

private:
  fs::path path_, dir_;
  GltfLoadOptions options_;
  tinygltf::Model model_;
  SceneData scene_;
  std::string rewritten_;  // the document tinygltf parses when not the file's own (see precheck)
  std::string fsError_;  // the first refusal of the file callbacks, more telling than tinygltf's
  std::map<std::string, fs::path> buffers_;  // the paths tinygltf may read (as it spells them)
  std::set<std::string> warned_;
  std::vector<std::string> warnings_;
  std::vector<int> meshOf_;  // glTF mesh -> scene mesh (-1: not used)
  std::map<int, int> materialOf_;  // glTF material (-1: the default) -> scene material
  std::map<std::pair<int, bool>, int> imageOf_;  // (glTF image, sRGB) -> scene image (-1: failed)

  void warnOnce(const std::string& key, const std::string& message) {
    if (warned_.insert(key).second) warnings_.push_back(path_.string() + ": " + message);
  }

  void noteExtension(const std::string& name) {
    if (!kSupportedExtensions.count(name)) warnOnce("ext:" + name, "extension " + name + " is not supported (ignored)");
  }
  void noteExtensions(const tinygltf::ExtensionMap& m) {
    for (const auto& [name, value] : m) noteExtension(name);
  }

  void checkSize(const fs::path& p, const std::string& what) {
    std::error_code ec;
    const uint64_t size = fs::file_size(p, ec);
    if (!ec && size > options_.maxFileBytes)
      throw Bad(what + " " + p.string() + " is " + num(size) + " bytes, over the limit of " + num(options_.maxFileBytes));
  }

  // The file a URI names, which must lie inside the scene's directory: relative, without "..",
  // and (symbolic links resolved) still inside. Says nothing yet about whether it exists.
  fs::path confine(const std::string& uri, const std::string& what) {
    const std::string p = decodeUri(uri, what);
    if (p.empty()) throw Bad(what + " has an empty uri");
    const size_t colon = p.find(':'), slash = p.find('/');
    if (p[0] == '/' || p[0] == '\\' || (colon != std::string::npos && (slash == std::string::npos || colon < slash)))
      throw Bad(what + " uri '" + uri + "' is not a relative path inside the scene's directory");
    if (p.find('\\') != std::string::npos || p.find('\0') != std::string::npos)
      throw Bad(what + " uri '" + uri + "' holds a backslash or NUL");
    for (const auto& part : fs::path(p))
      if (part == "..") throw Bad(what + " uri '" + uri + "' leaves the scene's directory");
    std::error_code ec;
    const fs::path full = fs::weakly_canonical(dir_ / p, ec);
    if (ec) throw Bad(what + " uri '" + uri + "': " + ec.message());
    const auto [end, rest] = std::mismatch(dir_.begin(), dir_.end(), full.begin(), full.end());
    if (end != dir_.end()) throw Bad(what + " uri '" + uri + "' leads outside the scene's directory");
    if (rest == full.end()) throw Bad(what + " uri '" + uri + "' names a directory (the scene's)");
    return full;
  }

  // A confined file that must exist as a regular file within the size limit.
  fs::path existing(const std::string& uri, const std::string& what) {
    const fs::path p = confine(uri, what);
    std::error_code ec;
    const auto st = fs::status(p, ec);
    if (!fs::exists(st)) throw Bad(what + " uri '" + uri + "': no such file");
    if (fs::is_directory(st)) throw Bad(what + " uri '" + uri + "' names a directory");
    if (!fs::is_regular_file(st)) throw Bad(what + " uri '" + uri + "' is not a regular file");
    checkSize(p, what);
    return p;
  }

  // What tinygltf 2.7 does not check and would read out of bounds or crash on, checked in the
  // JSON before it sees it: buffers (length >= 1, URIs confined, the GLB's BIN chunk long
  // enough) and images (URIs confined, a bufferView inside its buffer).
  void precheck(const Glb& glb, bool binary) {
    json doc = json::parse(glb.json.begin(), glb.json.end(), nullptr, false);
    if (doc.is_discarded()) throw Bad("not valid JSON");
    if (!doc.is_object()) throw Bad("the JSON is not an object");
    const auto array = [&](const char* key) -> const json& {
      if (doc.contains(key) && !doc[key].is_array()) throw Bad(std::string("'") + key + "' is not an array");
      return list(doc, key);
    };
    const auto index = [](const json& o, const char* key, const std::string& what) {
      const auto it = o.find(key);
      if (it == o.end() || !it->is_number_unsigned()) throw Bad(what + "." + key + " is missing or not an unsigned integer");
      return it->get<uint64_t>();
    };
    const json &buffers = array("buffers"), &views = array("bufferViews"), &images = array("images");
    std::vector<uint64_t> bufferBytes;
    std::vector<size_t> external;  // buffers in files of their own
    for (size_t i = 0; i < buffers.size(); ++i) {
      const std::string what = "buffer " + num(i);
      if (!buffers[i].is_object()) throw Bad(what + " is not an object");
      const uint64_t bytes = index(buffers[i], "byteLength", what);
      if (bytes == 0) throw Bad(what + " has byteLength 0");
      bufferBytes.push_back(bytes);
      const auto uri = buffers[i].find("uri");
      if (uri == buffers[i].end()) {
        if (!glb.binBytes) throw Bad(what + " has no uri and the file no GLB BIN chunk");
        if (bytes > glb.binBytes) throw Bad(what + " needs " + num(bytes) + " bytes, the GLB BIN chunk has " + num(glb.binBytes));
        continue;
      }
      if (!uri->is_string()) throw Bad(what + ".uri is not a string");
      const std::string u = uri->get<std::string>();
      if (isDataUri(u)) continue;
      const fs::path p = existing(u, what);
      if (const uint64_t size = fs::file_size(p); size != bytes)
        throw Bad(what + " uri '" + u + "' is " + num(size) + " bytes, its byteLength " + num(bytes));
      std::string spelled = dir_.string();  // as tinygltf's JoinPath writes it
      if (spelled.back() != '/') spelled += '/';
      buffers_[spelled + decodeUri(u, what)] = p;
      external.push_back(i);
    }
    for (size_t i = 0; i < images.size(); ++i) {
      const std::string what = "image " + num(i);
      if (!images[i].is_object()) throw Bad(what + " is not an object");
      if (const auto uri = images[i].find("uri"); uri != images[i].end()) {
        if (!uri->is_string()) throw Bad(what + ".uri is not a string");
        if (!isDataUri(uri->get<std::string>())) confine(uri->get<std::string>(), what);
      }
      if (!images[i].contains("bufferView")) continue;
      const uint64_t v = index(images[i], "bufferView", what);
      if (v >= views.size() || !views[v].is_object()) throw Bad(what + " names bufferView " + num(v) + ", which does not exist");
      const std::string vw = "bufferView " + num(v);
      const uint64_t b = index(views[v], "buffer", vw), length = index(views[v], "byteLength", vw);
      const uint64_t offset = views[v].contains("byteOffset") ? index(views[v], "byteOffset", vw) : 0;
      uint64_t end = 0;
      if (b >= bufferBytes.size()) throw Bad(vw + " names buffer " + num(b) + ", which does not exist");
      if (!mulAdd(1, offset, length, end) || end > bufferBytes[b])
        throw Bad(vw + " (of " + what + ") reads past the end of buffer " + num(b));
    }
    if (binary || options_.meshSource != MeshSource::Ewmesh) return;  // a GLB is parsed as it is
    // Buffer files only .ewmesh-backed meshes use are not read: tinygltf insists on every
    // buffer's bytes, so each becomes a one-byte stand-in in the document it parses. Nothing
    // reads an accessor into it in this mode; one that did would fail the bounds checks.
    const std::set<uint64_t> needed = neededBuffers(doc, views);
    bool changed = false;
    for (size_t i : external)
      if (!needed.count(i)) {
        doc["buffers"][i] = {{"byteLength", 1}, {"uri", "data:application/octet-stream;base64,AA=="}};
        changed = true;
      }
    if (changed) rewritten_ = doc.dump();
  }

  static const json& field(const json& o, const char* key) {
    static const json none;
    const auto it = o.is_object() ? o.find(key) : o.end();
    return o.is_object() && it != o.end() ? *it : none;
  }
  static const json& list(const json& o, const char* key) {
    static const json empty = json::array();
    const json& v = field(o, key);
    return v.is_array() ? v : empty;
  }

  // The buffers anything but an .ewmesh-backed mesh reads: other meshes, skins, animations,
  // images. Every buffer when an extension this loader does not know might point into one.
  static std::set<uint64_t> neededBuffers(const json& doc, const json& views) {
    std::set<uint64_t> all, accessors, viewsUsed, used;
    for (uint64_t b = 0; b < list(doc, "buffers").size(); ++b) all.insert(b);
    for (const char* key : {"extensionsUsed", "extensionsRequired"})
      for (const json& e : list(doc, key))
        if (!e.is_string() || (e != "KHR_lights_punctual" && e != "MSFT_texture_dds")) return all;
    const auto use = [](std::set<uint64_t>& to, const json& v) {
      if (v.is_number_unsigned()) to.insert(v.get<uint64_t>());
    };
    const auto useAll = [&](const json& attributes) {
      if (attributes.is_object())
        for (const json& a : attributes) use(accessors, a);
    };
    for (const json& m : list(doc, "meshes")) {
      if (field(field(m, "extras"), "ewmesh").is_string() && list(m, "primitives").size() == 1) continue;
      for (const json& p : list(m, "primitives")) {
        use(accessors, field(p, "indices"));
        useAll(field(p, "attributes"));
        for (const json& t : list(p, "targets")) useAll(t);
      }
    }
    for (const json& skin : list(doc, "skins")) use(accessors, field(skin, "inverseBindMatrices"));
    for (const json& anim : list(doc, "animations"))
      for (const json& sampler : list(anim, "samplers")) {
        use(accessors, field(sampler, "input"));
        use(accessors, field(sampler, "output"));
      }
    const json& accessorList = list(doc, "accessors");
    for (uint64_t a : accessors) {
      if (a >= accessorList.size()) return all;  // a bad reference: the checks after parsing name it
      const json& acc = accessorList[a];
      use(viewsUsed, field(acc, "bufferView"));
      use(viewsUsed, field(field(field(acc, "sparse"), "indices"), "bufferView"));
      use(viewsUsed, field(field(field(acc, "sparse"), "values"), "bufferView"));
    }
    for (const json& image : list(doc, "images")) use(viewsUsed, field(image, "bufferView"));
    for (uint64_t v : viewsUsed) {
      if (v >= views.size() || !field(views[v], "buffer").is_number_unsigned()) return all;
      used.insert(field(views[v], "buffer").get<uint64_t>());
    }
    return used;
  }

  // tinygltf reads through these only the buffer files precheck allowed; images it is refused,
  // so it keeps their uri and they are read below when a material uses them.
  static bool fileExists(const std::string& p, void* self) { return static_cast<Loader*>(self)->buffers_.count(p) > 0; }
  static std::string expand(const std::string& p, void*) { return p; }  // no ~, no variables
  static bool readWhole(std::vector<unsigned char>* out, std::string* err, const std::string& p, void* self) {
    auto* l = static_cast<Loader*>(self);
    const auto it = l->buffers_.find(p);
    std::string error;
    if (it == l->buffers_.end()) error = p + ": not a buffer of this scene";
    else if (readFile(it->second, *out, error)) return true;
    if (l->fsError_.empty()) l->fsError_ = error;
    if (err) *err = error;
    return false;
  }
  static bool writeWhole(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }
  // Keeps the encoded bytes of embedded images (data URIs, bufferViews) for readImage.
  static bool keepImage(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                        const unsigned char* bytes, int size, void*) {
    if (size < 0) return false;
    image->image.assign(bytes, bytes + size);
    return true;
  }

  void parse(std::span<const uint8_t> bytes, const Glb& glb, bool binary) {
    tinygltf::TinyGLTF gltf;
    gltf.SetFsCallbacks({&fileExists, &expand, &readWhole, &writeWhole, this});
    gltf.SetImageLoader(&keepImage, this);
    std::string err, warn;
    bool ok = false;
    try {
      const std::string_view text = rewritten_.empty() ? glb.json : rewritten_;
      ok = binary ? gltf.LoadBinaryFromMemory(&model_, &err, &warn, bytes.data(), static_cast<unsigned>(bytes.size()), dir_.string())
                  : gltf.LoadASCIIFromString(&model_, &err, &warn, text.data(), static_cast<unsigned>(text.size()), dir_.string());
    } catch (const std::exception& e) {
      err = e.what();
    }
    if (ok) return;
    if (!fsError_.empty()) throw Bad(fsError_);
    while (!err.empty() && err.back() == '\n') err.pop_back();
    for (char& c : err)
      if (c == '\n') c = ';';
    throw Bad("tinygltf: " + (err.empty() ? std::string("cannot parse it") : err));
  }

  // ---- accessors --------------------------------------------------------------------------

  // Where `count` elements of `elementBytes` begin, checked: the bufferView inside its buffer,
  // the elements inside the bufferView. `stride` comes back (the view's, or tight).
  const uint8_t* locate(int viewIndex, uint64_t offset, uint64_t count, uint64_t elementBytes, bool strided,
                        uint64_t& stride, const std::string& what) {
    if (viewIndex < 0 || static_cast<size_t>(viewIndex) >= model_.bufferViews.size())
      throw Bad(what + " names bufferView " + std::to_string(viewIndex) + ", which does not exist");
    const tinygltf::BufferView& v = model_.bufferViews[static_cast<size_t>(viewIndex)];
    const std::string view = "bufferView " + std::to_string(viewIndex);
    if (v.buffer < 0 || static_cast<size_t>(v.buffer) >= model_.buffers.size())
      throw Bad(view + " names buffer " + std::to_string(v.buffer) + ", which does not exist");
    const auto& data = model_.buffers[static_cast<size_t>(v.buffer)].data;
    uint64_t end = 0;
    if (!mulAdd(1, v.byteOffset, v.byteLength, end) || end > data.size())
      throw Bad(view + " reads past the end of buffer " + std::to_string(v.buffer));
    stride = strided && v.byteStride ? v.byteStride : elementBytes;
    if (stride < elementBytes) throw Bad(view + "'s byteStride " + num(stride) + " is shorter than an element of " + what);
    if (count == 0 || !mulAdd(count - 1, stride, elementBytes, end) || !mulAdd(1, end, offset, end) || end > v.byteLength)
      throw Bad(what + " reads past the end of " + view);
    return data.data() + v.byteOffset + offset;
  }

  const tinygltf::Accessor& accessor(int index, const std::string& what) {
    if (index < 0 || static_cast<size_t>(index) >= model_.accessors.size())
      throw Bad(what + " names accessor " + std::to_string(index) + ", which does not exist");
    const tinygltf::Accessor& a = model_.accessors[static_cast<size_t>(index)];
    if (a.count == 0) throw Bad("accessor " + std::to_string(index) + " has no elements");
    return a;
  }

  // A vertex attribute's accessor, checked (type, component type, where its elements lie)
  // before anything is allocated for it.
  struct Attribute {
    const tinygltf::Accessor* a = nullptr;
    std::string role, what;
    const uint8_t* data = nullptr;  // element 0; null without a bufferView (zeros, then sparse)
    uint64_t stride = 0, components = 0, componentBytes = 0;
  };

  Attribute attribute(int index, int components, const std::string& role) {
    Attribute at;
    at.role = role;
    at.what = "accessor " + std::to_string(index) + " (" + role + ")";
    const tinygltf::Accessor& a = accessor(index, role);
    at.a = &a;
    const int ct = a.componentType;
    if (ct != TINYGLTF_COMPONENT_TYPE_FLOAT && ct != TINYGLTF_COMPONENT_TYPE_BYTE && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        ct != TINYGLTF_COMPONENT_TYPE_SHORT && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT)
      throw Bad(at.what + " has component type " + std::to_string(ct) + ", not one a vertex attribute may have");
    if (tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type)) != components)
      throw Bad(at.what + " has " + std::to_string(tinygltf::GetNumComponentsInType(static_cast<uint32_t>(a.type))) +
                " components per element, expected " + std::to_string(components));
    at.components = static_cast<uint64_t>(components);
    at.componentBytes = static_cast<uint64_t>(tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(ct)));
    if (a.bufferView >= 0) at.data = locate(a.bufferView, a.byteOffset, a.count, at.components * at.componentBytes, true, at.stride, at.what);
    else if (!a.sparse.isSparse) throw Bad(at.what + " has neither a bufferView nor sparse values");
    return at;
  }

  // An attribute's `count` elements written to dst + e * dstStride (bytes) for element e:
  // floats as they are, normalised integers mapped to [0, 1] or [-1, 1], other integers by
  // value (KHR_mesh_quantization); zeros without a bufferView (spec); sparse substitutions
  // applied; every value checked finite.
  void readFloats(const Attribute& at, uint64_t count, uint8_t* dst, size_t dstStride) {
    const tinygltf::Accessor& a = *at.a;
    const std::string& what = at.what;
    if (a.count != count) throw Bad(at.role + " has " + num(a.count) + " elements, POSITION " + num(count));
    const int ct = a.componentType;
    const uint64_t n = at.components, cb = at.componentBytes;
    const auto read = [&](const uint8_t* p, uint64_t stride, uint64_t elements, auto&& target) {
      float v[4];
      for (uint64_t e = 0; e < elements; ++e, p += stride) {
        if (ct == TINYGLTF_COMPONENT_TYPE_FLOAT) std::memcpy(v, p, n * 4);
        else
          for (uint64_t c = 0; c < n; ++c) v[c] = component(p + c * cb, ct, a.normalized);
        if (!finite({v, n})) throw Bad(what + " holds a NaN or infinity (element " + num(e) + ")");
        std::memcpy(dst + target(e) * dstStride, v, n * 4);
      }
    };
    if (at.data) read(at.data, at.stride, a.count, [](uint64_t e) { return e; });
    else
      for (uint64_t e = 0; e < count; ++e) std::memset(dst + e * dstStride, 0, n * 4);
    if (!a.sparse.isSparse) return;
    uint64_t stride = 0;
    const auto& s = a.sparse;
    if (s.count < 1 || static_cast<uint64_t>(s.count) > a.count) throw Bad(what + " has a sparse count of " + std::to_string(s.count));
    if (!isIndexType(s.indices.componentType)) throw Bad(what + " has sparse indices of component type " + std::to_string(s.indices.componentType));
    if (s.indices.byteOffset < 0 || s.values.byteOffset < 0) throw Bad(what + " has a negative sparse byteOffset");
    const uint64_t ib = static_cast<uint64_t>(tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(s.indices.componentType)));
    const uint8_t* ip = locate(s.indices.bufferView, static_cast<uint64_t>(s.indices.byteOffset), static_cast<uint64_t>(s.count), ib,
                               false, stride, what + " sparse indices");
    std::vector<uint32_t> where(static_cast<size_t>(s.count));
    for (size_t k = 0; k < where.size(); ++k) {
      where[k] = indexAt(ip + k * ib, s.indices.componentType);
      if (where[k] >= a.count || (k > 0 && where[k] <= where[k - 1]))
        throw Bad(what + " sparse index " + num(k) + " is " + num(where[k]) + ": not increasing or past the " + num(a.count) + " elements");
    }
    const uint8_t* vp = locate(s.values.bufferView, static_cast<uint64_t>(s.values.byteOffset), static_cast<uint64_t>(s.count), n * cb,
                               false, stride, what + " sparse values");
    read(vp, stride, where.size(), [&](uint64_t k) { return uint64_t(where[k]); });
  }

  std::vector<uint32_t> readIndices(int index, const std::string& role) {
    const std::string what = "accessor " + std::to_string(index) + " (" + role + ")";
    const tinygltf::Accessor& a = accessor(index, role);
    if (!isIndexType(a.componentType)) throw Bad(what + " has component type " + std::to_string(a.componentType) + ", not u8, u16 or u32");
    if (a.type != TINYGLTF_TYPE_SCALAR) throw Bad(what + " is not SCALAR");
    if (a.bufferView < 0 || a.sparse.isSparse) throw Bad(what + ": indices must come from a bufferView, not sparse");
    const uint64_t ib = static_cast<uint64_t>(tinygltf::GetComponentSizeInBytes(static_cast<uint32_t>(a.componentType)));
    uint64_t stride = 0;
    const uint8_t* p = locate(a.bufferView, a.byteOffset, a.count, ib, true, stride, what);
    std::vector<uint32_t> out(a.count);
    for (size_t i = 0; i < out.size(); ++i, p += stride) out[i] = indexAt(p, a.componentType);
    return out;
  }

  // ---- meshes -----------------------------------------------------------------------------

  void readMeshes() {
    for (size_t m = 0; m < model_.meshes.size(); ++m) {
      if (meshOf_[m] < 0) continue;
      const tinygltf::Mesh& mesh = model_.meshes[m];
      MeshGroupData& group = scene_.meshes[static_cast<size_t>(meshOf_[m])];
      group.name = mesh.name.empty() ? "mesh " + num(m) : mesh.name;
      noteExtensions(mesh.extensions);
      if (!mesh.weights.empty()) warnOnce("morph", "morph targets are not supported (drawn in the base shape)");
      if (const tinygltf::Value* shell = member(mesh.extras, "roomShell")) group.roomShell = shell->IsBool() && shell->Get<bool>();
      const tinygltf::Value* ewmesh = member(mesh.extras, "ewmesh");
      if (options_.meshSource == MeshSource::Ewmesh && ewmesh && ewmesh->IsString()) {
        group.primitives.push_back(fromEwmesh(m, str(*ewmesh)));
        continue;
      }
      for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        PrimitiveData prim;
        if (primitive(m, p, prim)) group.primitives.push_back(std::move(prim));
      }
    }
  }

  int materialFor(int index, const std::string& what) {
    if (index < -1 || index >= static_cast<int>(model_.materials.size()))
      throw Bad(what + " names material " + std::to_string(index) + ", which does not exist");
    if (const auto it = materialOf_.find(index); it != materialOf_.end()) return it->second;
    MaterialData m = material(index);
    scene_.materials.push_back(std::move(m));
    return materialOf_[index] = static_cast<int>(scene_.materials.size() - 1);
  }

  std::string primitiveName(const std::string& mesh, size_t p, int material) {
    const std::string& mat = scene_.materials[static_cast<size_t>(material)].name;
    return mesh + "." + (mat.empty() ? num(p) : mat);
  }

  static void finish(PrimitiveData& p) {
    p.box = {p.mesh.vertices[0].position, p.mesh.vertices[0].position};
    for (const Vertex& v : p.mesh.vertices) {
      p.box.min = glm::min(p.box.min, v.position);
      p.box.max = glm::max(p.box.max, v.position);
    }
  }

  PrimitiveData fromEwmesh(size_t m, const std::string& uri) {
    const tinygltf::Mesh& mesh = model_.meshes[m];
    const std::string what = "mesh " + num(m);
    if (mesh.primitives.size() != 1) throw Bad(what + " names an .ewmesh but has " + num(mesh.primitives.size()) + " primitives, not 1");
    const tinygltf::Primitive& gp = mesh.primitives[0];
    if (gp.mode != -1 && gp.mode != TINYGLTF_MODE_TRIANGLES) throw Bad(what + " names an .ewmesh but is not a triangle list");
    MappedMesh file;
    std::string error;
    if (!mapMeshFile(existing(uri, what + " extras.ewmesh"), file, error)) throw Bad(what + ": " + error);
    if (const auto it = gp.attributes.find("POSITION"); it != gp.attributes.end()) {
      const tinygltf::Accessor& a = accessor(it->second, what + " POSITION");
      if (a.count != file.mesh.vertices.size())
        warnOnce("stale:" + num(m), what + ": its .ewmesh has " + num(file.mesh.vertices.size()) + " vertices, the glTF's POSITION " +
                                        num(a.count) + " (a stale bake?); drawn from the .ewmesh");
    }
    PrimitiveData p;
    p.material = materialFor(gp.material, what + " primitive 0");
    p.name = primitiveName(scene_.meshes[static_cast<size_t>(meshOf_[m])].name, 0, p.material);
    p.bounds = file.bounds;
    p.box = file.box;
    p.ewmesh = std::move(file);
    return p;
  }

  // One primitive as a triangle list; false (with a warning) when it has nothing to draw here.
  bool primitive(size_t m, size_t pi, PrimitiveData& out) {
    const tinygltf::Primitive& gp = model_.meshes[m].primitives[pi];
    const std::string what = "mesh " + num(m) + " primitive " + num(pi);
    noteExtensions(gp.extensions);
    const int mode = gp.mode < 0 ? TINYGLTF_MODE_TRIANGLES : gp.mode;
    if (mode < TINYGLTF_MODE_TRIANGLES || mode > TINYGLTF_MODE_TRIANGLE_FAN) {
      static const char* names[] = {"points", "lines", "line loops", "line strips"};
      const std::string name = mode >= 0 && mode < 4 ? names[mode] : "mode " + std::to_string(mode);
      warnOnce("mode:" + name, name + " are not supported (those primitives are skipped)");
      return false;
    }
    if (!gp.targets.empty()) warnOnce("morph", "morph targets are not supported (drawn in the base shape)");
    for (const auto& [name, index] : gp.attributes)
      if (name == "COLOR_0") warnOnce("color", "vertex colours are not supported (ignored)");
      else if (name.rfind("JOINTS_", 0) == 0 || name.rfind("WEIGHTS_", 0) == 0) warnOnce("skin", "skins are not supported (drawn in the bind pose)");
    const auto index = [&](const char* name) {
      const auto it = gp.attributes.find(name);
      return it == gp.attributes.end() ? -1 : it->second;
    };
    if (index("POSITION") < 0) {
      warnOnce("noposition", what + " has no POSITION (primitives without one are skipped)");
      return false;
    }
    // Straight into the vertices, one attribute after the other.
    const Attribute position = attribute(index("POSITION"), 3, what + " POSITION");
    const uint64_t n = position.a->count;
    if (n > std::min<uint64_t>(UINT32_MAX, options_.maxFileBytes / sizeof(Vertex))) throw Bad(what + " has too many vertices (" + num(n) + ")");
    std::vector<Vertex>& vs = out.mesh.vertices;
    vs.resize(n);
    uint8_t* base = reinterpret_cast<uint8_t*>(vs.data());
    readFloats(position, n, base + offsetof(Vertex, position), sizeof(Vertex));
    const auto fill = [&](const char* name, int components, size_t offset) {
      if (index(name) < 0) return false;
      readFloats(attribute(index(name), components, what + " " + name), n, base + offset, sizeof(Vertex));
      return true;
    };
    const bool hasNormal = fill("NORMAL", 3, offsetof(Vertex, normal)), hasTangent = fill("TANGENT", 4, offsetof(Vertex, tangent));
    fill("TEXCOORD_0", 2, offsetof(Vertex, uv));

    std::vector<uint32_t> raw;
    if (gp.indices >= 0) {
      raw = readIndices(gp.indices, what + " indices");
      for (size_t i = 0; i < raw.size(); ++i)
        if (raw[i] >= n) throw Bad(what + ": index " + num(i) + " is " + num(raw[i]) + ", past the " + num(n) + " vertices");
    } else {
      raw.resize(n);
      for (size_t i = 0; i < n; ++i) raw[i] = static_cast<uint32_t>(i);
    }
    std::vector<uint32_t>& tri = out.mesh.indices;
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      if (raw.size() % 3) throw Bad(what + " has " + num(raw.size()) + " vertex indices, not a whole number of triangles");
      tri = std::move(raw);
    } else {
      // The glTF spec's orders ("Primitive"): they keep every triangle counter-clockwise.
      for (size_t i = 0; i + 2 < raw.size(); ++i) {
        if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) tri.insert(tri.end(), {raw[i], raw[i + 1 + i % 2], raw[i + 2 - i % 2]});
        else tri.insert(tri.end(), {raw[i + 1], raw[i + 2], raw[0]});
      }
    }
    if (tri.empty()) {
      warnOnce("notriangles", what + " has no triangles (primitives without any are skipped)");
      return false;
    }

    for (Vertex& v : vs)
      if (hasNormal && glm::dot(v.normal, v.normal) < 1e-12f) {
        warnOnce("zeronormal", what + " has zero-length normals (replaced by +z; more primitives may have them)");
        v.normal = glm::vec3(0, 0, 1);
      }
    if (!hasNormal) {
      // Flat normals, as the glTF spec requires when NORMAL is missing: every triangle gets its
      // own three vertices with its face normal; the given tangents are to be ignored then too.
      std::vector<Vertex> flat(tri.size());
      for (size_t t = 0; t < tri.size(); t += 3) {
        const glm::vec3 a = vs[tri[t]].position, b = vs[tri[t + 1]].position, c = vs[tri[t + 2]].position;
        const glm::vec3 cr = glm::cross(b - a, c - a);
        const float len = glm::length(cr);
        const glm::vec3 face = len > 0.0f ? cr / len : glm::vec3(0, 0, 1);
        for (size_t k = 0; k < 3; ++k) {
          flat[t + k] = vs[tri[t + k]];
          flat[t + k].normal = face;
          tri[t + k] = static_cast<uint32_t>(t + k);
        }
      }
      vs = std::move(flat);
    }
    if (!hasTangent || !hasNormal) {
      computeTangents(out.mesh);
      // computeTangents makes w * cross(N, T) point along +v; glTF's normal maps have +y up in the
      // image, towards -v (the origin is at the top left), so its bitangent is the opposite one.
      for (Vertex& v : vs) v.tangent.w = -v.tangent.w;
    }
    out.material = materialFor(gp.material, what);
    out.name = primitiveName(scene_.meshes[static_cast<size_t>(meshOf_[m])].name, pi, out.material);
    out.bounds = computeBoundingSphere(vs);
    finish(out);
    return true;
  }

  // ---- materials and images ---------------------------------------------------------------

  MaterialData material(int index) {
    MaterialData md;
    if (index < 0) {  // glTF's default material: white, metallic 1, roughness 1
      md.name = "default";
      const BlinnPhong bp = blinnPhongFromMetallicRoughness(glm::vec3(1.0f), 1.0f, 1.0f);
      md.specular = bp.specular;
      md.shininess = bp.shininess;
      return md;
    }
    const tinygltf::Material& m = model_.materials[static_cast<size_t>(index)];
    const std::string what = "material " + std::to_string(index);
    md.name = m.name;
    noteExtensions(m.extensions);
    const auto& pbr = m.pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() == 4) md.baseColor = glm::vec4(pbr.baseColorFactor[0], pbr.baseColorFactor[1], pbr.baseColorFactor[2], pbr.baseColorFactor[3]);
    if (!finite({&md.baseColor.x, 4})) throw Bad(what + " has a baseColorFactor that is not finite");
    md.baseColor = glm::clamp(md.baseColor, 0.0f, 1.0f);
    const auto factor = [&](double v, const char* name) {
      if (!std::isfinite(v)) throw Bad(what + " has a " + name + " that is not finite");
      return glm::clamp(static_cast<float>(v), 0.0f, 1.0f);
    };
    const float metallic = factor(pbr.metallicFactor, "metallicFactor"), roughness = factor(pbr.roughnessFactor, "roughnessFactor");
    md.doubleSided = m.doubleSided;
    if (m.alphaMode != "OPAQUE") warnOnce("alpha", "alphaMode " + m.alphaMode + " is not supported (drawn opaque)");
    if (m.emissiveTexture.index >= 0 || (m.emissiveFactor.size() == 3 && (m.emissiveFactor[0] > 0 || m.emissiveFactor[1] > 0 || m.emissiveFactor[2] > 0)))
      warnOnce("emissive", "emission is not supported (ignored)");
    if (m.occlusionTexture.index >= 0) warnOnce("occlusion", "occlusion maps are not supported (ignored)");
    for (int texCoord : {pbr.baseColorTexture.texCoord, m.normalTexture.texCoord, pbr.metallicRoughnessTexture.texCoord})
      if (texCoord != 0) warnOnce("texcoord", "texture coordinate sets other than TEXCOORD_0 are not supported (TEXCOORD_0 used)");

    md.albedoImage = textureImage(pbr.baseColorTexture.index, true, what + " baseColorTexture");
    md.normalImage = textureImage(m.normalTexture.index, false, what + " normalTexture");
    if (md.normalImage >= 0) {
      const ImageData& img = scene_.images[static_cast<size_t>(md.normalImage)];
      md.normalIsDxt5nm = img.dds && img.dds->normalMap;
      md.normalScale = static_cast<float>(m.normalTexture.scale);
      if (!std::isfinite(md.normalScale)) throw Bad(what + " has a normalTexture.scale that is not finite");
    }

    // The project's extras: Blinn-Phong maps and terms glTF has no slot for.
    const auto number = [&](const char* key, float& to) {
      const tinygltf::Value* v = member(m.extras, key);
      if (!v) return false;
      if (!v->IsNumber() || !std::isfinite(v->GetNumberAsDouble())) throw Bad(what + " extras." + key + " is not a finite number");
      to = static_cast<float>(v->GetNumberAsDouble());
      return true;
    };
    const auto texture = [&](const char* key) -> std::optional<int> {
      const tinygltf::Value* v = member(m.extras, key);
      if (!v) return std::nullopt;
      if (!v->IsInt() || v->GetNumberAsInt() < 0) throw Bad(what + " extras." + key + " is not a texture index");
      return textureImage(v->GetNumberAsInt(), false, what + " extras." + key);
    };
    const std::optional<int> specularTexture = texture("specularTexture");
    md.heightImage = texture("heightTexture").value_or(-1);
    number("parallaxDepth", md.parallaxDepth);

    BlinnPhong bp = blinnPhongFromMetallicRoughness(md.baseColor, metallic, roughness);
    if (specularTexture) {
      md.specularImage = *specularTexture;
      bp.specular = 1.0f;  // the map holds the intensity
    } else if (pbr.metallicRoughnessTexture.index >= 0) {
      bp = specularFromMetallicRoughnessMap(pbr.metallicRoughnessTexture.index, md, metallic, roughness, what, bp);
    }
    number("specular", bp.specular);
    number("shininess", bp.shininess);
    md.specular = glm::clamp(bp.specular, 0.0f, kMaxSpecular);
    md.shininess = glm::clamp(bp.shininess, 1.0f, 255.0f);
    return md;
  }

  // A metallic-roughness map (roughness in green, metallic in blue) as a specular map: per texel
  // the intensity of blinnPhongFromMetallicRoughness; the shininess from the mean roughness.
  BlinnPhong specularFromMetallicRoughnessMap(int texture, MaterialData& md, float metallic, float roughness,
                                              const std::string& what, BlinnPhong fallback) {
    const int source = textureSource(texture, what + " metallicRoughnessTexture");
    ImageData mr;
    if (source < 0 || !options_.images || !image(source, mr)) return fallback;
    if (mr.dds) {
      warnOnce("mrdds", "block-compressed metallic-roughness maps are not supported (their factors used)");
      return fallback;
    }
    ImageData spec;
    spec.name = mr.name + " (specular)";
    spec.width = mr.width;
    spec.height = mr.height;
    spec.rgba.resize(mr.rgba.size());
    double roughSum = 0.0;
    const glm::vec3 base(md.baseColor);
    for (size_t i = 0; i < mr.rgba.size(); i += 4) {
      const float r = roughness * mr.rgba[i + 1] / 255.0f, m = metallic * mr.rgba[i + 2] / 255.0f;
      roughSum += r;
      const auto s = static_cast<uint8_t>(std::lround(255.0f * blinnPhongFromMetallicRoughness(base, m, r).specular));
      spec.rgba[i] = spec.rgba[i + 1] = spec.rgba[i + 2] = s;
      spec.rgba[i + 3] = 255;
    }
    scene_.images.push_back(std::move(spec));
    md.specularImage = static_cast<int>(scene_.images.size() - 1);
    const float meanRoughness = static_cast<float>(roughSum / static_cast<double>(mr.rgba.size() / 4));
    return {1.0f, blinnPhongFromMetallicRoughness(base, metallic, meanRoughness).shininess};
  }

  // A texture's image: the DDS one through MSFT_texture_dds when there is one; -1 for none.
  int textureSource(int texture, const std::string& what) {
    if (texture < 0) return -1;
    if (static_cast<size_t>(texture) >= model_.textures.size())
      throw Bad(what + " names texture " + std::to_string(texture) + ", which does not exist");
    const tinygltf::Texture& t = model_.textures[static_cast<size_t>(texture)];
    int source = t.source;
    for (const auto& [name, value] : t.extensions) {
      noteExtension(name);
      if (const tinygltf::Value* s = name == "MSFT_texture_dds" ? member(value, "source") : nullptr) {
        if (!s->IsInt()) throw Bad("texture " + std::to_string(texture) + " MSFT_texture_dds.source is not an index");
        source = s->GetNumberAsInt();
      }
    }
    if (source < 0) warnOnce("nosource:" + std::to_string(texture), "texture " + std::to_string(texture) + " has no image (drawn without it)");
    else if (static_cast<size_t>(source) >= model_.images.size())
      throw Bad("texture " + std::to_string(texture) + " names image " + std::to_string(source) + ", which does not exist");
    return source;
  }

  // The scene image of a texture, loaded once per colour space; -1 when there is none or it
  // cannot be read (with a warning: the material is drawn without that map).
  int textureImage(int texture, bool srgb, const std::string& what) {
    const int source = textureSource(texture, what);
    if (source < 0 || !options_.images) return -1;
    const auto key = std::make_pair(source, srgb);
    if (const auto it = imageOf_.find(key); it != imageOf_.end()) return it->second;
    ImageData img;
    if (!image(source, img)) return imageOf_[key] = -1;
    img.srgb = srgb;
    scene_.images.push_back(std::move(img));
    return imageOf_[key] = static_cast<int>(scene_.images.size() - 1);
  }

  bool image(int index, ImageData& img) {
    std::string why;
    if (readImage(index, img, why)) return true;
    warnings_.push_back(path_.string() + ": " + why + " (drawn without it)");
    return false;
  }

  bool readImage(int index, ImageData& img, std::string& why) {
    tinygltf::Image& gi = model_.images[static_cast<size_t>(index)];
    img.name = !gi.name.empty() ? gi.name : !gi.uri.empty() && !isDataUri(gi.uri) ? gi.uri : "image " + std::to_string(index);
    std::vector<uint8_t> bytes;
    std::string label = img.name;
    const std::string what = "image " + std::to_string(index) + " ('" + img.name + "')";
    if (!gi.image.empty()) {
      bytes = gi.image;  // embedded: tinygltf handed them to keepImage
    } else if (!gi.uri.empty() && !isDataUri(gi.uri)) {
      try {
        img.path = existing(gi.uri, "image " + std::to_string(index));
      } catch (const Bad& e) {
        why = e.what();
        return false;
      }
      label = img.path.string();
      if (const DdsMap m = mapDdsFile(img.path, img.dds.emplace(), why); m != DdsMap::NotDds)  // uploaded from the mapping
        return m == DdsMap::Mapped && (img.width = img.dds->width, img.height = img.dds->height, true);
      img.dds.reset();
      if (!readFile(img.path, bytes, why)) return false;
    } else {
      why = what + " has no data";
      return false;
    }
    if (bytes.size() >= 4 && std::memcmp(bytes.data(), "DDS ", 4) == 0) {
      img.dds.emplace();
      if (!decodeDds(bytes, label, *img.dds, why)) return false;
      img.width = img.dds->width;
      img.height = img.dds->height;
      return true;
    }
    static const uint8_t png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'}, jpeg[3] = {0xff, 0xd8, 0xff};
    const char* ext = bytes.size() >= 8 && std::memcmp(bytes.data(), png, 8) == 0    ? "png"
                      : bytes.size() >= 3 && std::memcmp(bytes.data(), jpeg, 3) == 0 ? "jpg"
                                                                                      : nullptr;
    if (!ext) {
      why = what + " is not a PNG, JPEG or DDS image";
      return false;
    }
    if (decodePicture(bytes, ext, img, why)) return true;
    why = what + ": " + why;
    return false;
  }

  // PNG or JPEG bytes to RGBA8 through OpenImageIO, the size checked before any pixel is read.
  bool decodePicture(std::span<const uint8_t> bytes, const char* ext, ImageData& img, std::string& why) {
    OIIO::Filesystem::IOMemReader memory(bytes.data(), bytes.size());
    auto in = OIIO::ImageInput::open(std::string("image.") + ext, nullptr, &memory);
    if (!in) {
      why = "cannot decode it (" + OIIO::geterror() + ")";
      return false;
    }
    const OIIO::ImageSpec& spec = in->spec();
    const uint64_t w = static_cast<uint64_t>(std::max(spec.width, 0)), h = static_cast<uint64_t>(std::max(spec.height, 0));
    const int channels = spec.nchannels;
    if (w == 0 || h == 0 || spec.depth != 1 || channels < 1 || channels > 4 || w * h > options_.maxImagePixels) {
      why = std::to_string(spec.width) + "x" + std::to_string(spec.height) + "x" + std::to_string(channels) + " is not a size this loader takes";
      return false;
    }
    std::vector<uint8_t> px(w * h * static_cast<uint64_t>(channels));
    if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, px.data())) {
      why = "cannot decode it (" + in->geterror() + ")";
      return false;
    }
    img.width = static_cast<int>(w);
    img.height = static_cast<int>(h);
    img.rgba.resize(w * h * 4);
    for (uint64_t i = 0; i < w * h; ++i) {
      const uint8_t* s = &px[i * static_cast<uint64_t>(channels)];
      uint8_t* d = &img.rgba[i * 4];
      const bool grey = channels < 3;
      d[0] = s[0];
      d[1] = grey ? s[0] : s[1];
      d[2] = grey ? s[0] : s[2];
      d[3] = channels == 2 ? s[1] : channels == 4 ? s[3] : 255;
    }
    return true;
  }

  // ---- nodes and lights -------------------------------------------------------------------

  struct LightUse {
    int light;
    glm::mat4 world;
  };
  std::vector<LightUse> lightUses_;

  glm::mat4 local(const tinygltf::Node& n, const std::string& what) {
    const auto check = [&](const std::vector<double>& v, std::initializer_list<size_t> sizes, const char* name) {
      if (std::find(sizes.begin(), sizes.end(), v.size()) == sizes.end()) throw Bad(what + " has a " + name + " of " + num(v.size()) + " numbers");
      for (double d : v)
        if (!std::isfinite(d)) throw Bad(what + " has a " + name + " that is not finite");
    };
    check(n.matrix, {0, 16}, "matrix");
    check(n.translation, {0, 3}, "translation");
    check(n.rotation, {0, 4}, "rotation");
    check(n.scale, {0, 3}, "scale");
    if (!n.matrix.empty()) {
      glm::mat4 m;
      for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = static_cast<float>(n.matrix[static_cast<size_t>(i)]);  // column-major, as GLM
      return m;
    }
    glm::mat4 m(1.0f);
    if (!n.translation.empty()) m[3] = glm::vec4(glm::make_vec3(n.translation.data()), 1.0f);
    if (!n.rotation.empty()) {
      glm::quat q(static_cast<float>(n.rotation[3]), static_cast<float>(n.rotation[0]), static_cast<float>(n.rotation[1]),
                  static_cast<float>(n.rotation[2]));  // glTF stores x, y, z, w
      const float len = glm::length(q);
      if (!(len > 1e-6f)) throw Bad(what + " has a rotation that is not a unit quaternion");
      m = m * glm::mat4_cast(q / len);
    }
    if (!n.scale.empty()) m = m * glm::scale(glm::mat4(1.0f), glm::vec3(glm::make_vec3(n.scale.data())));
    return m;
  }

  void readNodes() {
    const size_t count = model_.nodes.size();
    std::vector<int> parent(count, -1);
    for (size_t i = 0; i < count; ++i)
      for (int c : model_.nodes[i].children) {
        if (c < 0 || static_cast<size_t>(c) >= count) throw Bad("node " + num(i) + " has child " + std::to_string(c) + ", which does not exist");
        if (static_cast<size_t>(c) == i) throw Bad("node " + num(i) + " is its own child");
        if (parent[static_cast<size_t>(c)] >= 0)
          throw Bad("node " + std::to_string(c) + " is a child of both node " + std::to_string(parent[static_cast<size_t>(c)]) + " and node " + num(i));
        parent[static_cast<size_t>(c)] = static_cast<int>(i);
      }
    // With one parent each, the nodes a walk down from the parentless ones misses are in a cycle.
    std::vector<int> roots;
    if (!model_.scenes.empty()) {
      const int s = model_.defaultScene < 0 ? 0 : model_.defaultScene;
      if (static_cast<size_t>(s) >= model_.scenes.size()) throw Bad("the default scene " + std::to_string(s) + " does not exist");
      for (int r : model_.scenes[static_cast<size_t>(s)].nodes) {
        if (r < 0 || static_cast<size_t>(r) >= count) throw Bad("scene " + std::to_string(s) + " names node " + std::to_string(r) + ", which does not exist");
        if (parent[static_cast<size_t>(r)] >= 0)
          throw Bad("scene " + std::to_string(s) + " names node " + std::to_string(r) + ", a child of node " + std::to_string(parent[static_cast<size_t>(r)]));
        roots.push_back(r);
      }
    } else {
      for (size_t i = 0; i < count; ++i)
        if (parent[i] < 0) roots.push_back(static_cast<int>(i));
    }
    std::vector<bool> reached(count, false);
    // Depth first in document order; every tree, to find cycles anywhere; only the scene's are drawn.
    std::vector<std::pair<int, glm::mat4>> todo;
    for (size_t i = count; i-- > 0;)
      if (parent[i] < 0) todo.push_back({static_cast<int>(i), glm::mat4(1.0f)});
    std::vector<bool> inScene(count, false);
    for (int r : roots) inScene[static_cast<size_t>(r)] = true;
    meshOf_.assign(model_.meshes.size(), -1);
    while (!todo.empty()) {
      const auto [i, parentWorld] = todo.back();
      todo.pop_back();
      const auto u = static_cast<size_t>(i);
      reached[u] = true;
      const tinygltf::Node& n = model_.nodes[u];
      const std::string what = "node " + num(u);
      const glm::mat4 world = parentWorld * local(n, what);
      for (auto c = n.children.rbegin(); c != n.children.rend(); ++c) {
        inScene[static_cast<size_t>(*c)] = inScene[u];
        todo.push_back({*c, world});
      }
      if (!inScene[u]) continue;
      noteExtensions(n.extensions);
      if (n.skin >= 0) warnOnce("skin", "skins are not supported (drawn in the bind pose)");
      if (n.camera >= 0) warnOnce("camera", "cameras are not used (the view is framed on the scene's bounds)");
      if (!n.weights.empty()) warnOnce("morph", "morph targets are not supported (drawn in the base shape)");
      if (const auto it = n.extensions.find("KHR_lights_punctual"); it != n.extensions.end()) {
        const tinygltf::Value* l = member(it->second, "light");
        if (!l || !l->IsInt()) throw Bad(what + " KHR_lights_punctual.light is not an index");
        lightUses_.push_back({l->GetNumberAsInt(), world});
      }
      if (n.mesh < 0) continue;
      if (static_cast<size_t>(n.mesh) >= model_.meshes.size()) throw Bad(what + " names mesh " + std::to_string(n.mesh) + ", which does not exist");
      int& sceneMesh = meshOf_[static_cast<size_t>(n.mesh)];
      if (sceneMesh < 0) {
        sceneMesh = static_cast<int>(scene_.meshes.size());
        scene_.meshes.emplace_back();
      }
      scene_.instances.push_back({sceneMesh, world, n.name.empty() ? what : n.name});
    }
    for (size_t i = 0; i < count; ++i)
      if (!reached[i]) throw Bad("node " + num(i) + " is its own ancestor (a cycle in the node hierarchy)");
    if (scene_.instances.empty()) throw Bad("the scene places no meshes");
  }

  void readBoundsAndLights() {
    // Bounds first: the default light goes above them.
    bool first = true;
    for (const InstanceData& inst : scene_.instances)
      for (const PrimitiveData& p : scene_.meshes[static_cast<size_t>(inst.mesh)].primitives)
        for (int c = 0; c < 8; ++c) {
          const glm::vec3 corner(c & 1 ? p.box.max.x : p.box.min.x, c & 2 ? p.box.max.y : p.box.min.y, c & 4 ? p.box.max.z : p.box.min.z);
          const glm::vec3 w(inst.world * glm::vec4(corner, 1.0f));
          scene_.bounds.min = first ? w : glm::min(scene_.bounds.min, w);
          scene_.bounds.max = first ? w : glm::max(scene_.bounds.max, w);
          first = false;
        }
    if (first) throw Bad("the scene has no triangles to draw");
    if (!finite({&scene_.bounds.min.x, 3}) || !finite({&scene_.bounds.max.x, 3})) throw Bad("the scene's bounds are not finite (a node transform overflows)");

    for (const LightUse& use : lightUses_) {
      if (use.light < 0 || static_cast<size_t>(use.light) >= model_.lights.size())
        throw Bad("a node names light " + std::to_string(use.light) + ", which does not exist");
      const tinygltf::Light& l = model_.lights[static_cast<size_t>(use.light)];
      const std::string what = "light " + std::to_string(use.light);
      if (l.type == "directional") {
        warnOnce("directional", "directional lights are not supported (ignored)");
        continue;
      }
      if (l.type == "spot") warnOnce("spot", "spot lights are drawn as point lights (their cone ignored)");
      else if (l.type != "point") throw Bad(what + " has type '" + l.type + "'");
      if (l.range > 0.0) warnOnce("range", "light ranges are not supported (the light falls off as 1/d^2 without a cut-off)");
      PointLight p;
      p.position = glm::vec3(use.world[3]);
      if (!l.color.empty()) {
        if (l.color.size() != 3) throw Bad(what + " has a color of " + num(l.color.size()) + " numbers");
        p.color = glm::vec3(l.color[0], l.color[1], l.color[2]);
      }
      p.intensity = static_cast<float>(l.intensity);
      p.attenuation = {kLightCore, 0.0f, 1.0f};
      if (const tinygltf::Value* att = member(l.extras, "attenuation")) {
        if (!att->IsArray() || att->ArrayLen() != 3) throw Bad(what + " extras.attenuation is not [constant, linear, quadratic]");
        for (int k = 0; k < 3; ++k) {
          if (!att->Get(k).IsNumber()) throw Bad(what + " extras.attenuation is not [constant, linear, quadratic]");
          p.attenuation[k] = static_cast<float>(att->Get(k).GetNumberAsDouble());
        }
      }
      // The project's extra: the ambient term of the room the light hangs in (the first light's).
      if (const tinygltf::Value* amb = member(l.extras, "ambient"); amb && scene_.lights.empty()) {
        if (!amb->IsArray() || amb->ArrayLen() != 3) throw Bad(what + " extras.ambient is not [r, g, b]");
        for (int k = 0; k < 3; ++k) {
          if (!amb->Get(k).IsNumber() || !std::isfinite(amb->Get(k).GetNumberAsDouble()) || amb->Get(k).GetNumberAsDouble() < 0)
            throw Bad(what + " extras.ambient is not [r, g, b] of finite numbers >= 0");
          scene_.ambient[k] = static_cast<float>(amb->Get(k).GetNumberAsDouble());
        }
      }
      if (!finite({&p.position.x, 3}) || !finite({&p.color.x, 3}) || !std::isfinite(p.intensity) || !finite({&p.attenuation.x, 3}))
        throw Bad(what + " has a value that is not finite");
      if (p.intensity < 0.0f || glm::any(glm::lessThan(p.color, glm::vec3(0.0f))) || glm::any(glm::lessThan(p.attenuation, glm::vec3(0.0f))) ||
          p.attenuation == glm::vec3(0.0f))
        throw Bad(what + " has a negative colour, intensity or attenuation, or no attenuation at all");
      scene_.lights.push_back(p);
    }
    if (scene_.lights.empty()) scene_.lights.push_back(defaultLight(scene_.bounds));
  }
};

}  // namespace

bool loadGltfScene(const fs::path& path, const GltfLoadOptions& options, SceneData& out, std::string& error) {
  try {
    Loader loader(path, options);
    out = loader.load();
    return true;
  } catch (const Bad& e) {
    error = path.string() + ": " + e.what();
  } catch (const std::bad_alloc&) {
    error = path.string() + ": out of memory";
  } catch (const std::exception& e) {
    error = path.string() + ": " + e.what();
  }
  return false;
}

}  // namespace ew
