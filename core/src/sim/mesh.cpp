#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "vantage/errors.hpp"
#include "vantage/sim/scene.hpp"

namespace vantage::sim {

void Mesh::append(const Mesh& o) {
  const int base = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), o.vertices.begin(), o.vertices.end());
  for (const auto& t : o.triangles) triangles.push_back(t + Eigen::Vector3i::Constant(base));
}

Box3d Mesh::bounds() const {
  Box3d b;
  for (const auto& v : vertices) b.extend(v.cast<double>());
  return b;
}

double Mesh::area() const {
  double a = 0;
  for (const auto& t : triangles)
    a += 0.5 * (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]).norm();
  return a;
}

Mesh makeBox(const Eigen::Vector3d& size) {
  Mesh m;
  const Eigen::Vector3f h = (0.5 * size).cast<float>();
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  // Outward-facing (counter-clockwise seen from outside).
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) m.triangles.emplace_back(t[0], t[1], t[2]);
  return m;
}

Mesh makeCone(double r0, double r1, double height, int segments) {
  Mesh m;
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * M_PI * i / segments;
    m.vertices.emplace_back(float(r0 * std::cos(a)), float(r0 * std::sin(a)), 0.f);
    m.vertices.emplace_back(float(r1 * std::cos(a)), float(r1 * std::sin(a)), float(height));
  }
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    m.triangles.emplace_back(2 * i, 2 * j, 2 * i + 1);
    m.triangles.emplace_back(2 * j, 2 * j + 1, 2 * i + 1);
  }
  return m;
}

Mesh makeCylinder(double r, double h, int segments, bool bottom_cap, bool top_cap) {
  Mesh m = makeCone(r, r, h, segments);
  for (auto& v : m.vertices) v.z() -= float(h / 2);
  const int c0 = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0.f, 0.f, float(-h / 2));
  m.vertices.emplace_back(0.f, 0.f, float(h / 2));
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    if (bottom_cap) m.triangles.emplace_back(c0, 2 * j, 2 * i);
    if (top_cap) m.triangles.emplace_back(c0 + 1, 2 * i + 1, 2 * j + 1);
  }
  return m;
}

Mesh makeSphere(double r, int segments) {
  Mesh m;
  const int rings = std::max(3, segments / 2);
  for (int i = 0; i <= rings; ++i) {
    const double th = M_PI * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double ph = 2.0 * M_PI * j / segments;
      m.vertices.emplace_back(float(r * std::sin(th) * std::cos(ph)), float(r * std::sin(th) * std::sin(ph)),
                              float(r * std::cos(th)));
    }
  }
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const int a = i * segments + j, b = i * segments + (j + 1) % segments;
      const int c = a + segments, d = b + segments;
      m.triangles.emplace_back(a, c, b);
      m.triangles.emplace_back(b, c, d);
    }
  return m;
}

Mesh transformed(const Mesh& mesh, const Pose& T, const Eigen::Vector3d& scale) {
  Mesh out = mesh;
  for (auto& v : out.vertices) v = (T * (v.cast<double>().cwiseProduct(scale))).cast<float>();
  return out;
}

Mesh transformed(const Mesh& mesh, const Pose& T, double scale) {
  return transformed(mesh, T, Eigen::Vector3d::Constant(scale));
}

namespace {
void collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, Mesh& out) {
  const aiMatrix4x4 T = parent * node->mTransformation;
  for (unsigned k = 0; k < node->mNumMeshes; ++k) {
    const aiMesh* am = scene->mMeshes[node->mMeshes[k]];
    const int base = static_cast<int>(out.vertices.size());
    for (unsigned i = 0; i < am->mNumVertices; ++i) {
      const aiVector3D v = T * am->mVertices[i];
      out.vertices.emplace_back(v.x, v.y, v.z);
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      out.triangles.emplace_back(base + int(face.mIndices[0]), base + int(face.mIndices[1]),
                                 base + int(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) collect(scene, node->mChildren[c], T, out);
}
}  // namespace

// Assimp trusts the counts a file declares: a PLY header claiming 10^8 vertices in an 89-byte
// file allocates gigabytes, a header cut short makes its reader spin, and a truncated binary body
// leaves out-of-range indices. The counts are checked against the file's size here first.
namespace {

constexpr std::uintmax_t kMaxMeshBytes = 1ull << 30;

[[noreturn]] void broken(const std::string& path, const std::string& why) {
  throw IoError("mesh '" + path + "' is broken: " + why);
}

std::string lower(std::string s) {
  for (auto& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

int plyTypeSize(const std::string& t) {
  static const std::map<std::string, int> sizes = {{"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},
                                                   {"short", 2}, {"ushort", 2},  {"int16", 2},  {"uint16", 2},
                                                   {"int", 4},   {"uint", 4},    {"int32", 4},  {"uint32", 4},
                                                   {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  auto it = sizes.find(t);
  return it == sizes.end() ? 0 : it->second;
}

unsigned long long count(const std::string& path, const std::string& text, const std::string& what) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long n = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno || text[0] == '-') broken(path, what + " '" + text + "' is not a count");
  return n;
}

void checkPly(const std::string& path, std::ifstream& in, std::uintmax_t size) {
  std::string line;
  std::getline(in, line);
  if (line != "ply" && line != "ply\r") broken(path, "a .ply file must start with the line 'ply'");
  std::string format;
  struct Element {
    std::string name;
    unsigned long long count = 0;
    unsigned long long fixed_bytes = 0, scalars = 0;  // per item: fixed-size properties; list counts
  };
  std::vector<Element> elements;
  bool ended = false;
  for (int lines = 0; lines < 10000 && std::getline(in, line); ++lines) {
    if (in.eof()) break;  // a last line without its newline: the header is cut short
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "end_header") {
      ended = true;
      break;
    }
    if (key == "format") {
      ls >> format;
    } else if (key == "element") {
      Element e;
      std::string n;
      ls >> e.name >> n;
      e.count = count(path, n, "element " + e.name + " count");
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) broken(path, "a PLY property before any element");
      std::string type;
      ls >> type;
      Element& e = elements.back();
      if (type == "list") {
        std::string count_type, item_type;
        ls >> count_type >> item_type;
        if (!plyTypeSize(count_type) || !plyTypeSize(item_type))
          broken(path, "unknown PLY list type in '" + line + "'");
        e.fixed_bytes += plyTypeSize(count_type);
      } else {
        if (!plyTypeSize(type)) broken(path, "unknown PLY property type '" + type + "'");
        e.fixed_bytes += plyTypeSize(type);
      }
      ++e.scalars;
    } else if (key != "comment" && key != "obj_info" && !key.empty()) {
      broken(path, "unexpected PLY header line '" + line + "'");
    }
  }
  if (!ended) broken(path, "the PLY header has no 'end_header' (the file is cut short or not a PLY)");
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
    broken(path, "unknown PLY format '" + format + "'");
  const std::uintmax_t body = size - std::uintmax_t(in.tellg());
  // Each value takes at least its binary size, or in ASCII a digit and a separator.
  long double least = 0;
  for (const auto& e : elements) least += (long double)e.count * (format == "ascii" ? 2.0L * e.scalars : e.fixed_bytes);
  if (least > (long double)body + 1) {
    std::string declared;
    for (const auto& e : elements) declared += (declared.empty() ? "" : ", ") + std::to_string(e.count) + " " + e.name;
    broken(path, "its header declares " + declared + ", which need at least " +
                     std::to_string((unsigned long long)least) + " bytes, but the file holds " + std::to_string(body) +
                     " after its header (truncated?)");
  }
}

void checkStl(const std::string& path, std::ifstream& in, std::uintmax_t size) {
  char head[84] = {};
  in.read(head, 84);
  const bool ascii = std::string(head, std::min<std::size_t>(5, std::size_t(in.gcount()))) == "solid";
  if (in.gcount() < 84) {
    if (!ascii) broken(path, "a binary STL needs an 84-byte header; the file has " + std::to_string(size) + " bytes");
    return;
  }
  std::uint32_t n = 0;
  std::memcpy(&n, head + 80, 4);
  const std::uintmax_t binary_size = 84 + 50ull * n;
  // "solid" may also begin a binary file's header; its size then matches the declared count.
  if (!ascii && binary_size > size)
    broken(path, "its header declares " + std::to_string(n) + " triangles (" + std::to_string(binary_size) +
                     " bytes), but the file has " + std::to_string(size) + " (truncated?)");
}

void checkOff(const std::string& path, std::ifstream& in, std::uintmax_t size) {
  std::string magic;
  in >> magic;
  if (magic.find("OFF") == std::string::npos) broken(path, "an .off file must start with 'OFF'");
  std::string nv, nf;
  in >> nv >> nf;
  const long double least = 2.0L * 3 * count(path, nv, "vertex count") + 2.0L * 4 * count(path, nf, "face count");
  if (least > (long double)size) broken(path, "its header declares more vertices and faces than the file can hold");
}

void checkMeshFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw IoError("mesh file '" + path + "' does not exist or is not a file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw IoError("mesh file '" + path + "' cannot be read: " + ec.message());
  if (size > kMaxMeshBytes)
    throw IoError("mesh file '" + path + "' has " + std::to_string(size >> 20) + " MiB; meshes up to " +
                  std::to_string(kMaxMeshBytes >> 20) + " MiB are read (decimate it, e.g. with MeshLab)");
  if (size == 0) broken(path, "the file is empty");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("mesh file '" + path + "' cannot be opened");
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (ext == ".ply")
    checkPly(path, in, size);
  else if (ext == ".stl")
    checkStl(path, in, size);
  else if (ext == ".off")
    checkOff(path, in, size);
}

}  // namespace

Mesh loadMesh(const std::string& path) {
  checkMeshFile(path);
  Assimp::Importer importer;
  // ValidateDataStructure rejects what a parser let through (indices out of range, ...) before
  // the other steps work on it.
  const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
  const auto unreadable = [&] {
    return IoError("cannot read mesh '" + path + "': " + importer.GetErrorString() +
                   " (supported: PLY, OBJ, OFF, STL and the other formats Assimp reads)");
  };
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) throw unreadable();
  // Assimp's PLY reader can leave a mesh's primitive types disagreeing with its faces (a face list
  // of mixed sizes), and Triangulate then aborts the process on an assertion (found by fuzzing).
  // The types are recomputed from the faces before the remaining steps run.
  for (unsigned k = 0; k < scene->mNumMeshes; ++k) {
    aiMesh* am = scene->mMeshes[k];
    unsigned types = 0;
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const unsigned n = am->mFaces[f].mNumIndices;
      if (n == 0) broken(path, "a face has no vertices");
      types |= n == 1   ? aiPrimitiveType_POINT
               : n == 2 ? aiPrimitiveType_LINE
               : n == 3 ? aiPrimitiveType_TRIANGLE
                        : aiPrimitiveType_POLYGON;
    }
    am->mPrimitiveTypes = types;
  }
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode) throw unreadable();
  Mesh m;
  collect(scene, scene->mRootNode, aiMatrix4x4(), m);
  if (m.triangles.empty()) throw IoError("mesh '" + path + "' contains no triangles");
  for (const auto& v : m.vertices)
    if (!v.allFinite()) throw IoError("mesh '" + path + "' has non-finite vertex coordinates");
  const int n = int(m.vertices.size());
  for (const auto& t : m.triangles)
    if ((t.array() < 0).any() || (t.array() >= n).any()) broken(path, "a face refers to a vertex it does not have");
  return m;
}

}  // namespace vantage::sim
