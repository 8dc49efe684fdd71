#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_support.hpp"
#include "vantage/errors.hpp"
#include "vantage/io.hpp"

using namespace vantage;
namespace fs = std::filesystem;

namespace {
// A PLY file's header, through "end_header\n".
std::string readHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string header, line;
  while (std::getline(in, line)) {
    header += line + "\n";
    if (line == "end_header") break;
  }
  return header;
}
}  // namespace

TEST(Io, AtomicWriteLeavesNothingHalfWritten) {
  const std::string dir = test::tempDir("io");
  const std::string path = dir + "/out.txt";
  writeFileAtomically(path, [](std::ostream& o) { o << "complete\n"; });
  // A writer that fails midway: the old file stays as it was and no temporary is left.
  EXPECT_THROW(writeFileAtomically(path,
                                   [](std::ostream& o) {
                                     o << "partial";
                                     throw IoError("disk full");
                                   }),
               IoError);
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "complete");
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) (void)e, ++files;
  EXPECT_EQ(files, 1);
  EXPECT_THROW(writeFileAtomically(dir + "/no/such/dir/x.txt", [](std::ostream& o) { o << 1; }), IoError);
}

TEST(Io, PcdRoundTripKeepsPointsAndViewpoint) {
  const std::string dir = test::tempDir("pcd");
  std::vector<Eigen::Vector3f> pts = {{1, 2, 3}, {-0.5f, 0.25f, 4}};
  Pose vp = Pose::Identity();
  vp.translation() = Eigen::Vector3d(0.5, 0, 1);
  writePcd(dir + "/c.pcd", pts, vp);
  const auto back = readPcd(dir + "/c.pcd");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_TRUE(back[1].isApprox(pts[1]));
  std::ifstream in(dir + "/c.pcd");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("VIEWPOINT 0.5 0 1 1 0 0 0"), std::string::npos);
  writePly(dir + "/m.ply", pts);
  const std::string header = readHeader(dir + "/m.ply");
  EXPECT_EQ(header.rfind("ply\n", 0), 0u);
  EXPECT_NE(header.find("element vertex 2\n"), std::string::npos);
  EXPECT_EQ(fs::file_size(dir + "/m.ply"), header.size() + 2 * 12);  // three floats a vertex
}

// A box's 8 vertices and 12 triangles: the header counts them, each triangle is a count byte
// and three ints, and the bytes after the header read back as the vertices and indices.
TEST(Io, MeshPlyHoldsVerticesAndTriangles) {
  const std::string dir = test::tempDir("mesh_ply");
  const std::vector<Eigen::Vector3f> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const std::vector<Eigen::Vector3i> t = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  writeMeshPly(dir + "/t.ply", v, t);
  const std::string header = readHeader(dir + "/t.ply");
  EXPECT_NE(header.find("element vertex 4\n"), std::string::npos);
  EXPECT_NE(header.find("element face 4\nproperty list uchar int vertex_indices\n"), std::string::npos);
  ASSERT_EQ(fs::file_size(dir + "/t.ply"), header.size() + 4 * 12 + 4 * 13);
  std::ifstream in(dir + "/t.ply", std::ios::binary);
  in.seekg(std::streamoff(header.size()));
  Eigen::Vector3f p;
  for (int i = 0; i < 4; ++i) {
    in.read(reinterpret_cast<char*>(p.data()), 12);
    EXPECT_EQ(p, v[std::size_t(i)]);
  }
  for (int i = 0; i < 4; ++i) {
    char n = 0;
    Eigen::Vector3i f;
    in.read(&n, 1);
    in.read(reinterpret_cast<char*>(f.data()), 12);
    EXPECT_EQ(n, 3);
    EXPECT_EQ(f, t[std::size_t(i)]);
  }
}
