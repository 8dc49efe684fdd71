#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>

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

Mesh loadMesh(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw IoError("mesh file '" + path + "' does not exist or is not a file");
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw IoError("cannot read mesh '" + path + "': " + importer.GetErrorString() +
                  " (supported: PLY, OBJ, OFF, STL and the other formats Assimp reads)");
  Mesh m;
  collect(scene, scene->mRootNode, aiMatrix4x4(), m);
  if (m.triangles.empty()) throw IoError("mesh '" + path + "' contains no triangles");
  for (const auto& v : m.vertices)
    if (!v.allFinite()) throw IoError("mesh '" + path + "' has non-finite vertex coordinates");
  return m;
}

}  // namespace vantage::sim
