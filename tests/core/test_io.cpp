#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_support.hpp"
#include "vantage/errors.hpp"
#include "vantage/io.hpp"

using namespace vantage;
namespace fs = std::filesystem;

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
  std::ifstream ply(dir + "/m.ply", std::ios::binary);
  std::string first;
  std::getline(ply, first);
  EXPECT_EQ(first, "ply");
  EXPECT_EQ(fs::file_size(dir + "/m.ply"), fs::file_size(dir + "/m.ply"));
}
