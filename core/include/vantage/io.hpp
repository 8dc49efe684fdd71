#pragma once
// Output helpers: every file is written to a temporary sibling and renamed into place, so a
// crash never leaves a half-written file under the final name.
#include <functional>
#include <ostream>
#include <string>

namespace vantage {

/// Calls `write` on a stream to `path`.tmp.<pid>, flushes, then renames it onto `path`.
/// Throws IoError naming the path; the temporary file is removed on failure.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

/// Same for writers that need a file name (PCL, OctoMap): `write(tmp_path)`.
void writeFileAtomicallyVia(const std::string& path, const std::function<void(const std::string& tmp)>& write);

void ensureDirectory(const std::string& dir);

/// Makes `dir` an empty run folder: creates it, accepts it empty, and otherwise refuses it
/// (ConfigError) unless `overwrite`, which clears it — only when it holds a Vantage run
/// (config.resolved.yaml or summary.json), never an arbitrary folder.
void prepareRunDirectory(const std::string& dir, bool overwrite);

}  // namespace vantage

#include <Eigen/Core>
#include <vector>

#include "vantage/geometry.hpp"

namespace vantage {
/// Binary PCD v0.7 (PCL's format) with the sensor pose in VIEWPOINT, written atomically.
void writePcd(const std::string& path, const std::vector<Eigen::Vector3f>& points,
              const Pose& viewpoint = Pose::Identity());
/// Reads x y z of a PCD written by writePcd or by PCL (ascii or binary, float xyz first).
std::vector<Eigen::Vector3f> readPcd(const std::string& path);
}  // namespace vantage

namespace vantage {
/// Binary little-endian PLY with float x y z vertices (MeshLab, CloudCompare, PCL read it), atomically.
void writePly(const std::string& path, const std::vector<Eigen::Vector3f>& points);
/// The same with triangles (a "face" element of int vertex indices), atomically.
void writeMeshPly(const std::string& path, const std::vector<Eigen::Vector3f>& vertices,
                  const std::vector<Eigen::Vector3i>& triangles);
}  // namespace vantage
