#include "ply.hpp"

#include <zlib.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace ew::bake {

namespace {
enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64, None };

Type typeOf(const std::string& t) {
  if (t == "char" || t == "int8") return Type::Int8;
  if (t == "uchar" || t == "uint8") return Type::UInt8;
  if (t == "short" || t == "int16") return Type::Int16;
  if (t == "ushort" || t == "uint16") return Type::UInt16;
  if (t == "int" || t == "int32") return Type::Int32;
  if (t == "uint" || t == "uint32") return Type::UInt32;
  if (t == "float" || t == "float32") return Type::Float32;
  if (t == "double" || t == "float64") return Type::Float64;
  return Type::None;
}

size_t sizeOf(Type t) {
  switch (t) {
    case Type::Int8: case Type::UInt8: return 1;
    case Type::Int16: case Type::UInt16: return 2;
    case Type::Int32: case Type::UInt32: case Type::Float32: return 4;
    case Type::Float64: return 8;
    case Type::None: break;
  }
  return 0;
}

struct Property {
  std::string name;
  Type type = Type::None;
  Type countType = Type::None;  // lists only
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> properties;
};

// Reads values either from ASCII text or from little-endian binary, with bounds checks.
struct Reader {
  const std::string& data;
  size_t at;
  bool binary;
  const std::string& name;

  [[noreturn]] void fail(const std::string& why) const { throw std::runtime_error(name + ": " + why); }

  double value(Type t) {
    if (!binary) {
      while (at < data.size() && std::isspace(static_cast<unsigned char>(data[at]))) ++at;
      if (at >= data.size()) fail("ends in the middle of the data (truncated)");
      double v = 0;
      const auto r = std::from_chars(data.data() + at, data.data() + data.size(), v);
      if (r.ec != std::errc()) fail("bad number at byte " + std::to_string(at));
      at = static_cast<size_t>(r.ptr - data.data());
      return v;
    }
    const size_t n = sizeOf(t);
    if (at + n > data.size()) fail("ends in the middle of the data (truncated)");
    const char* p = data.data() + at;
    at += n;
    switch (t) {
      case Type::Int8: return static_cast<int8_t>(*p);
      case Type::UInt8: return static_cast<uint8_t>(*p);
      case Type::Int16: { int16_t v; std::memcpy(&v, p, 2); return v; }
      case Type::UInt16: { uint16_t v; std::memcpy(&v, p, 2); return v; }
      case Type::Int32: { int32_t v; std::memcpy(&v, p, 4); return v; }
      case Type::UInt32: { uint32_t v; std::memcpy(&v, p, 4); return v; }
      case Type::Float32: { float v; std::memcpy(&v, p, 4); return v; }
      case Type::Float64: { double v; std::memcpy(&v, p, 8); return v; }
      case Type::None: break;
    }
    return 0;
  }
};
}  // namespace

PlyMesh parsePly(const std::string& data, const std::string& name) {
  const auto fail = [&](const std::string& why) { throw std::runtime_error(name + ": " + why); };
  const size_t end = data.find("end_header");
  if (data.rfind("ply", 0) != 0 || end == std::string::npos) fail("not a PLY file (no 'ply' ... 'end_header')");
  size_t body = data.find('\n', end);
  if (body == std::string::npos) fail("nothing after the header");
  ++body;
  std::istringstream header(data.substr(0, end));
  std::string line;
  std::vector<Element> elements;
  bool binary = false;
  while (std::getline(header, line)) {
    std::istringstream w(line);
    std::string key;
    w >> key;
    if (key == "format") {
      std::string f;
      w >> f;
      if (f == "binary_little_endian") binary = true;
      else if (f != "ascii") fail("format '" + f + "' is not supported (ascii, binary_little_endian)");
    } else if (key == "element") {
      Element e;
      w >> e.name >> e.count;
      if (!w) fail("malformed element line: " + line);
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) fail("property before any element");
      Property p;
      std::string t;
      w >> t;
      if (t == "list") {
        std::string ct, vt;
        w >> ct >> vt;
        p.countType = typeOf(ct);
        p.type = typeOf(vt);
        if (p.countType == Type::None || p.type == Type::None) fail("unknown list types in: " + line);
      } else {
        p.type = typeOf(t);
        if (p.type == Type::None) fail("unknown property type in: " + line);
      }
      w >> p.name;
      elements.back().properties.push_back(p);
    }
  }
  PlyMesh mesh;
  Reader r{data, body, binary, name};
  uint64_t vertexCount = 0;
  for (const Element& e : elements) {
    if (e.name == "vertex") {
      int ix = -1, iy = -1, iz = -1;
      for (size_t i = 0; i < e.properties.size(); ++i) {
        if (e.properties[i].countType != Type::None) fail("list properties on vertices are not supported");
        if (e.properties[i].name == "x") ix = static_cast<int>(i);
        if (e.properties[i].name == "y") iy = static_cast<int>(i);
        if (e.properties[i].name == "z") iz = static_cast<int>(i);
      }
      if (ix < 0 || iy < 0 || iz < 0) fail("vertices lack x, y or z");
      // Each vertex needs at least one byte (binary) or two characters (ASCII): bound the
      // allocation by the file before trusting the header.
      if (e.count > data.size()) fail("the header claims " + std::to_string(e.count) + " vertices, more than the file can hold");
      vertexCount = e.count;
      mesh.positions.resize(e.count);
      for (uint64_t v = 0; v < e.count; ++v)
        for (size_t i = 0; i < e.properties.size(); ++i) {
          const double x = r.value(e.properties[i].type);
          if (static_cast<int>(i) == ix) mesh.positions[v].x = static_cast<float>(x);
          if (static_cast<int>(i) == iy) mesh.positions[v].y = static_cast<float>(x);
          if (static_cast<int>(i) == iz) mesh.positions[v].z = static_cast<float>(x);
        }
      for (const glm::vec3& p : mesh.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) fail("a vertex is not finite");
    } else if (e.name == "face") {
      if (e.count > data.size()) fail("the header claims " + std::to_string(e.count) + " faces, more than the file can hold");
      mesh.indices.reserve(e.count * 3);
      for (uint64_t f = 0; f < e.count; ++f)
        for (const Property& p : e.properties) {
          if (p.countType == Type::None) {  // a scalar face property: skip it
            r.value(p.type);
            continue;
          }
          const double n = r.value(p.countType);
          if (n < 3 || n > 64) fail("face " + std::to_string(f) + " has " + std::to_string(n) + " corners");
          uint32_t first = 0, prev = 0;
          for (int k = 0; k < static_cast<int>(n); ++k) {
            const double idx = r.value(p.type);
            if (idx < 0 || idx >= static_cast<double>(vertexCount))
              fail("face " + std::to_string(f) + " names vertex " + std::to_string(static_cast<long long>(idx)) + " of " + std::to_string(vertexCount));
            const auto i = static_cast<uint32_t>(idx);
            if (k == 0) first = i;
            else if (k >= 2) mesh.indices.insert(mesh.indices.end(), {first, prev, i});
            prev = i;
          }
        }
    } else {  // an element we do not use: read past it
      for (uint64_t n = 0; n < e.count; ++n)
        for (const Property& p : e.properties) {
          const double count = p.countType == Type::None ? 1 : r.value(p.countType);
          if (count < 0 || count > 1e6) fail("bad list length in element '" + e.name + "'");
          for (int k = 0; k < static_cast<int>(count); ++k) r.value(p.type);
        }
    }
  }
  if (mesh.positions.empty() || mesh.indices.empty()) fail("no vertices or no faces");
  return mesh;
}

PlyMesh loadPly(const std::filesystem::path& path) {
  // gzread reads gzip and plain files alike.
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error(path.string() + ": cannot open");
  std::string data;
  char buffer[1 << 16];
  int n = 0;
  while ((n = gzread(f, buffer, sizeof buffer)) > 0) data.append(buffer, static_cast<size_t>(n));
  int err = 0;
  const char* msg = gzerror(f, &err);
  const bool failed = n < 0 || (err != Z_OK && err != Z_STREAM_END);
  const std::string why = failed ? msg : "";
  gzclose(f);
  if (failed) throw std::runtime_error(path.string() + ": " + why);
  return parsePly(data, path.string());
}

}  // namespace ew::bake
