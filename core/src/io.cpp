#include "vantage/io.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "vantage/errors.hpp"

namespace fs = std::filesystem;

namespace vantage {

static std::string tempSibling(const std::string& path) { return path + ".tmp." + std::to_string(::getpid()); }

void writeFileAtomicallyVia(const std::string& path, const std::function<void(const std::string&)>& write) {
  const std::string tmp = tempSibling(path);
  try {
    write(tmp);
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) throw IoError("cannot move '" + tmp + "' to '" + path + "': " + ec.message());
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  writeFileAtomicallyVia(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError("cannot open '" + tmp + "' for writing");
    write(out);
    out.flush();
    if (!out) throw IoError("error while writing '" + path + "'");
  });
}

void prepareRunDirectory(const std::string& dir, bool overwrite) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw ConfigError("--out " + dir + ": exists and is not a folder");
  if (!fs::exists(dir, ec) || fs::is_empty(dir, ec)) return ensureDirectory(dir);
  if (!overwrite)
    throw ConfigError("--out " + dir +
                      ": the folder already holds files (a previous run?); choose another --out, or "
                      "add --overwrite to clear it first");
  if (!fs::exists(fs::path(dir) / "config.resolved.yaml") && !fs::exists(fs::path(dir) / "summary.json"))
    throw ConfigError("--out " + dir +
                      ": --overwrite clears only a Vantage run folder (with config.resolved.yaml or "
                      "summary.json), and this one holds other files; choose another --out");
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    fs::remove_all(e.path(), ec);
    if (ec) throw IoError("--overwrite: cannot remove '" + e.path().string() + "': " + ec.message());
  }
}

void ensureDirectory(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError("cannot create directory '" + dir + "': " + ec.message());
}

}  // namespace vantage

#include <Eigen/Geometry>
#include <cstring>
#include <sstream>

namespace vantage {

void writePcd(const std::string& path, const std::vector<Eigen::Vector3f>& pts, const Pose& vp) {
  writeFileAtomically(path, [&](std::ostream& out) {
    const Eigen::Quaterniond q(vp.linear());
    const Eigen::Vector3d t = vp.translation();
    out << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 "
           "1\n"
        << "WIDTH " << pts.size() << "\nHEIGHT 1\nVIEWPOINT " << t.x() << " " << t.y() << " " << t.z() << " " << q.w()
        << " " << q.x() << " " << q.y() << " " << q.z() << "\nPOINTS " << pts.size() << "\nDATA binary\n";
    // One write: per point, the stream's bookkeeping cost more than the bytes (a demo writes 40
    // clouds of 300,000 points).
    static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "points are packed x, y, z floats");
    out.write(reinterpret_cast<const char*>(pts.data()), std::streamsize(pts.size() * sizeof(Eigen::Vector3f)));
  });
}

std::vector<Eigen::Vector3f> readPcd(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot open PCD '" + path + "'");
  std::string line, data;
  std::size_t n = 0, fields = 0;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "POINTS") ls >> n;
    if (key == "FIELDS") {
      std::string f;
      while (ls >> f) ++fields;
    }
    if (key == "DATA") {
      ls >> data;
      break;
    }
  }
  std::vector<Eigen::Vector3f> pts(n);
  if (data == "binary") {
    std::vector<float> row(fields);
    for (std::size_t i = 0; i < n; ++i) {
      in.read(reinterpret_cast<char*>(row.data()), std::streamsize(fields * sizeof(float)));
      pts[i] = Eigen::Vector3f(row[0], row[1], row[2]);
    }
  } else if (data == "ascii") {
    for (std::size_t i = 0; i < n; ++i) {
      std::getline(in, line);
      std::istringstream ls(line);
      ls >> pts[i].x() >> pts[i].y() >> pts[i].z();
    }
  } else {
    throw IoError("PCD '" + path + "': unsupported DATA '" + data + "'");
  }
  if (!in) throw IoError("PCD '" + path + "' is truncated");
  return pts;
}

}  // namespace vantage

namespace vantage {
namespace {
// Binary PLY: the vertices, and a face element when `triangles` is given (even empty).
void writePlyFile(const std::string& path, const std::vector<Eigen::Vector3f>& vertices,
                  const std::vector<Eigen::Vector3i>* triangles) {
  writeFileAtomically(path, [&](std::ostream& out) {
    out << "ply\nformat binary_little_endian 1.0\ncomment written by vantage\nelement vertex " << vertices.size()
        << "\nproperty float x\nproperty float y\nproperty float z\n";
    if (triangles) out << "element face " << triangles->size() << "\nproperty list uchar int vertex_indices\n";
    out << "end_header\n";
    for (const auto& p : vertices) out.write(reinterpret_cast<const char*>(p.data()), 3 * sizeof(float));
    if (!triangles) return;
    const char three = 3;
    for (const auto& t : *triangles) {
      out.write(&three, 1);
      out.write(reinterpret_cast<const char*>(t.data()), 3 * sizeof(int));
    }
  });
}
}  // namespace

void writePly(const std::string& path, const std::vector<Eigen::Vector3f>& pts) { writePlyFile(path, pts, nullptr); }

void writeMeshPly(const std::string& path, const std::vector<Eigen::Vector3f>& vertices,
                  const std::vector<Eigen::Vector3i>& triangles) {
  writePlyFile(path, vertices, &triangles);
}
}  // namespace vantage
