#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <iostream>
#include <random>
#include <set>

#include "vantage/distance_transform.hpp"
#include "vantage/occupancy_grid.hpp"
#include "vantage/sparse_occupancy_grid.hpp"
#include "vantage/world_model.hpp"

using namespace vantage;

TEST(OccupancyGrid, SnapshotMatchesTheMap) {
  WorldModel map;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<Eigen::Vector3d> cells;
  for (int i = 0; i < 200; ++i) {
    Eigen::Vector3d p(u(rng), u(rng), 1.0 + u(rng));
    map.setCell(p, i % 2 ? 0.9 : 0.2);
    cells.push_back(p);
  }
  map.finishEdits();
  const OccupancyGrid grid(map, Box3d(Eigen::Vector3d(-0.6, -0.6, 0.4), Eigen::Vector3d(0.6, 0.6, 1.6)));
  EXPECT_EQ(grid.nx(), 48);
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d p = k < 200 ? cells[k] : Eigen::Vector3d(u(rng), u(rng), 1.0 + u(rng));
    int c[3];
    for (int a = 0; a < 3; ++a) c[a] = int(std::floor((p[a] - grid.origin()[a]) / grid.resolution()));
    EXPECT_NEAR(grid.at(c[0], c[1], c[2]), map.occupancy(p), 1e-6);
  }
}

TEST(OccupancyGrid, AxisRayVisitsCellsInOrder) {
  WorldModel map;
  const OccupancyGrid grid(map, Box3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.25, 0.1, 0.1)));
  std::vector<std::size_t> seen;
  grid.traverse({-1, 0.0125, 0.0125}, {1, 0, 0}, 0.0, 10.0, [&](std::size_t idx, float p, double, double) {
    EXPECT_FLOAT_EQ(p, 0.5f);
    seen.push_back(idx);
    return true;
  });
  ASSERT_EQ(seen.size(), 10u);  // the ray enters at x = 0 and crosses 10 cells of 2.5 cm
  for (int i = 0; i < 10; ++i) EXPECT_EQ(seen[i], grid.index(i, 0, 0));
  // The kernel stops the ray.
  int visited = 0;
  grid.traverse({-1, 0.0125, 0.0125}, {1, 0, 0}, 0.0, 10.0,
                [&](std::size_t, float, double, double) { return ++visited < 3; });
  EXPECT_EQ(visited, 3);
}

// Amanatides-Woo against dense sampling: the traversal is 6-connected, starts and ends in the
// cells of its end points, and contains every cell a fine sampling of the segment lands in.
TEST(OccupancyGrid, TraversalAgreesWithDenseSampling) {
  WorldModel map;
  const Box3d region(Eigen::Vector3d(-0.5, -0.5, -0.5), Eigen::Vector3d(0.5, 0.5, 0.5));
  const OccupancyGrid grid(map, region);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.45, 0.45);
  auto cellOf = [&](const Eigen::Vector3d& p) {
    int c[3];
    for (int a = 0; a < 3; ++a) c[a] = int(std::floor((p[a] - grid.origin()[a]) / grid.resolution()));
    return grid.index(c[0], c[1], c[2]);
  };
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    const Eigen::Vector3d d = b - a;
    std::vector<std::size_t> cells;
    grid.traverse(a, d, 0.0, 1.0, [&](std::size_t idx, float, double, double) {
      cells.push_back(idx);
      return true;
    });
    ASSERT_FALSE(cells.empty());
    EXPECT_EQ(cells.front(), cellOf(a));
    EXPECT_EQ(cells.back(), cellOf(b));
    const std::set<std::size_t> set(cells.begin(), cells.end());
    EXPECT_EQ(set.size(), cells.size()) << "a cell visited twice";
    for (std::size_t i = 1; i < cells.size(); ++i) {
      const std::size_t diff = cells[i] > cells[i - 1] ? cells[i] - cells[i - 1] : cells[i - 1] - cells[i];
      const std::size_t nx = std::size_t(grid.nx()), nxy = nx * std::size_t(grid.ny());
      EXPECT_TRUE(diff == 1 || diff == nx || diff == nxy) << "not 6-connected";
    }
    for (int s = 0; s <= 4000; ++s) {
      const Eigen::Vector3d p = a + d * (s / 4000.0);
      EXPECT_TRUE(set.count(cellOf(p))) << "sample " << s << " of trial " << trial;
    }
  }
}

// Where a ray crosses two or three cell faces at once, the walk steps along x only when x's face
// comes strictly first, else along y only when y's comes strictly before z's, else along z (the
// rule every engine and snapshot shares, in the walk with masks and in the one with branches).
TEST(OccupancyGrid, TiesBetweenAxesStepXOnlyWhenStrictlyFirstThenY) {
  WorldModel map;
  const double r = map.resolution();
  const OccupancyGrid grid(map, Box3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(10 * r)));
  ASSERT_EQ(grid.origin(), Eigen::Vector3d::Zero());
  const auto walk = [&](const Eigen::Vector3d& o, const Eigen::Vector3d& d, std::size_t cells) {
    std::vector<std::array<int, 3>> out;
    std::vector<double> exits;
    grid.traverse(o, d, 0.0, 100.0, [&](std::size_t idx, float, double, double t_exit) {
      const int i = int(idx);
      out.push_back({i % grid.nx(), (i / grid.nx()) % grid.ny(), i / (grid.nx() * grid.ny())});
      exits.push_back(t_exit);
      return out.size() < cells;
    });
    return std::make_pair(out, exits);
  };
  using C = std::vector<std::array<int, 3>>;
  // From a cell corner along the diagonal: three faces at every step of r; z, then y, then x.
  const auto [diagonal, exits] = walk(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 1, 1), 7);
  EXPECT_EQ(diagonal, (C{{0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {1, 1, 1}, {1, 1, 2}, {1, 2, 2}, {2, 2, 2}}));
  // The faces of a tie are crossed at one t: the cells between them are left as they are entered.
  EXPECT_EQ(exits[0], r);
  EXPECT_EQ(exits[1], r);
  EXPECT_EQ(exits[2], r);
  EXPECT_EQ(exits[3], 2 * r);
  // In the plane z = r / 2 (no z face ahead): x and y tie, y goes first.
  EXPECT_EQ(walk(Eigen::Vector3d(0, 0, r / 2), Eigen::Vector3d(1, 1, 0), 5).first,
            (C{{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 2, 0}, {2, 2, 0}}));
  // x and z tie (no y face ahead): z goes first.
  EXPECT_EQ(walk(Eigen::Vector3d(0, r / 2, 0), Eigen::Vector3d(1, 0, 1), 5).first,
            (C{{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 2}, {2, 0, 2}}));
  // Backwards from the far corner: the same rule on the faces below.
  const double e = 10 * r;
  EXPECT_EQ(walk(Eigen::Vector3d(e, e, e), Eigen::Vector3d(-1, -1, -1), 4).first,
            (C{{9, 9, 9}, {9, 9, 8}, {9, 8, 8}, {8, 8, 8}}));
}

// A caller that knows its segment lies inside the grid (Segment::Inside, as the ray caster's
// views do) skips the clip: the same cells with the same probabilities and the same t's, bit for
// bit, in the dense and the sparse snapshot.
TEST(OccupancyGrid, InsideSegmentsWalkAsClippedOnes) {
  WorldModel map;
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-0.4, 0.4), pr(0.05, 0.95);
  for (int i = 0; i < 4000; ++i) {
    const double x = u(rng), y = u(rng), z = u(rng);
    map.setCell(Eigen::Vector3d(x, y, z), pr(rng));
  }
  map.finishEdits();
  const Box3d region(Eigen::Vector3d::Constant(-0.5), Eigen::Vector3d::Constant(0.5));
  const OccupancyGrid dense(map, region);
  const SparseOccupancyGrid sparse(map, region);
  struct Visit {
    float p;
    double t_enter, t_exit;
    bool operator==(const Visit& o) const { return p == o.p && t_enter == o.t_enter && t_exit == o.t_exit; }
  };
  const auto record = [](const auto& grid, const Eigen::Vector3d& a, const Eigen::Vector3d& d, double t0, double t1,
                         Segment segment) {
    std::vector<Visit> out;
    grid.traverse(
        a, RayDirection(d, grid.resolution()), t0, t1,
        [&](std::size_t, float p, double te, double tx) {
          out.push_back({p, te, tx});
          return true;
        },
        segment);
    return out;
  };
  std::size_t cells = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    // Ends a cell or more inside; every fifth direction along a grid axis or plane.
    const Eigen::Vector3d a(u(rng), u(rng), u(rng));
    Eigen::Vector3d d = Eigen::Vector3d(u(rng), u(rng), u(rng)) - a;
    if (trial % 5 == 0) d[trial / 5 % 3] = 0.0;
    if (trial % 10 == 0) d[(trial / 5 + 1) % 3] = 0.0;
    const double t0 = trial % 3 == 0 ? 0.0 : 0.3, t1 = 1.0;
    const auto clipped = record(dense, a, d, t0, t1, Segment::Clip);
    EXPECT_EQ(record(dense, a, d, t0, t1, Segment::Inside), clipped) << "trial " << trial;
    EXPECT_EQ(record(sparse, a, d, t0, t1, Segment::Inside), clipped) << "trial " << trial;
    EXPECT_EQ(record(sparse, a, d, t0, t1, Segment::Clip), clipped) << "trial " << trial;
    cells += clipped.size();
  }
  EXPECT_GT(cells, 2000u * 10);  // the segments cross cells of many probabilities, not one or two
}

// Where a ray crosses blocks of one value (absent, or held at one value throughout), traverseRuns
// hands over their cells as counts: expanded, they are the walk's cells in the walk's order, also
// on rays along an axis or a plane, ending outside the snapshot or stopped by a cell; false from
// `run` stops the ray before that run. Blocks of one value above `most` are walked.
TEST(SparseOccupancyGrid, LeapsOverBlocksOfOneValueWithTheWalksCellsInItsOrder) {
  WorldModel map;
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pr(0.05, 0.95);
  const Box3d region(Eigen::Vector3d::Constant(-1.2), Eigen::Vector3d::Constant(1.2));
  const Eigen::Vector3d lo = SparseOccupancyGrid(map, region).origin();
  const double cell = map.resolution();
  // Whole blocks of one value: 0.3 (free space seen alike) and 0.9 (above `most`).
  for (int k = 0; k < 40; ++k) {
    const int b[3] = {int(rng() % 12), int(rng() % 12), int(rng() % 12)};
    const double value = k % 8 == 0 ? 0.9 : 0.3;
    for (int z = 0; z < 8; ++z)
      for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x)
          map.setCell(lo + cell * Eigen::Vector3d(b[0] * 8 + x + 0.5, b[1] * 8 + y + 0.5, b[2] * 8 + z + 0.5), value);
  }
  for (int k = 0; k < 12; ++k) {  // clusters of cells of many values, absent blocks between them
    const Eigen::Vector3d c(u(rng), u(rng), u(rng));
    for (int i = 0; i < 150; ++i) map.setCell(c + 0.1 * Eigen::Vector3d(u(rng), u(rng), u(rng)), pr(rng));
  }
  map.finishEdits();
  const SparseOccupancyGrid grid(map, region);
  const OccupancyGrid dense(map, region);
  for (int z = 0; z < dense.nz(); ++z)
    for (int y = 0; y < dense.ny(); ++y)
      for (int x = 0; x < dense.nx(); ++x) ASSERT_EQ(grid.at(x, y, z), dense.at(x, y, z)) << x << " " << y << " " << z;
  EXPECT_GT(grid.uniformBlocks(), 20u);
  EXPECT_LT(grid.uniformBlocks(), grid.blocks());
  const double res = grid.resolution();
  std::size_t cells = 0, skipped = 0, runs = 0, refused = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Eigen::Vector3d a = 1.1 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    Eigen::Vector3d d = 1.1 * Eigen::Vector3d(u(rng), u(rng), u(rng)) - a;
    if (trial % 5 == 0) d[trial / 5 % 3] = 0.0;
    if (trial % 10 == 0) d[(trial / 5 + 1) % 3] = 0.0;
    const RayDirection ray(d, res);
    const double t0 = trial % 3 == 0 ? 0.0 : 0.2, t1 = trial % 4 == 0 ? 2.5 : 1.0;  // 2.5: out of the box
    const double t_last = t1 - 2.0 * res / d.norm();
    const bool stops = trial % 2 == 1;  // at the first cell above 0.8
    std::vector<float> walk, leaps;
    grid.traverse(a, ray, t0, t1, [&](std::size_t, float p, double, double) {
      walk.push_back(p);
      return !(stops && p > 0.8f);
    });
    const auto cell = [&](std::size_t, float p, double, double) {
      leaps.push_back(p);
      return !(stops && p > 0.8f);
    };
    grid.traverseRuns(a, ray, t0, t1, t_last, 0.8f, cell, [&](std::uint64_t n, float p) {
      EXPECT_GT(n, 0u);
      leaps.insert(leaps.end(), n, p);
      skipped += n, ++runs;
      return true;
    });
    ASSERT_EQ(leaps, walk) << "trial " << trial;
    cells += walk.size();
    // Refusing the first run: the walk's cells before it, and no more.
    leaps.clear();
    std::size_t before = walk.size();
    grid.traverseRuns(a, ray, t0, t1, t_last, 0.8f, cell, [&](std::uint64_t, float) {
      before = leaps.size();
      return false;
    });
    ASSERT_EQ(leaps, std::vector<float>(walk.begin(), walk.begin() + long(before))) << "trial " << trial;
    refused += before < walk.size();
  }
  std::cout << "[ measured ] " << cells << " cells, " << skipped << " of them in " << runs << " runs, "
            << grid.uniformBlocks() << " of " << grid.blocks() << " blocks of one value\n";
  EXPECT_GT(skipped, cells / 2);  // measured 176,693 of 227,528 cells, in 4,011 runs
  EXPECT_GT(refused, 1000u);
}

// The walk with masks (cache-resident snapshots) and the one with branches (larger ones) visit
// the same cells with the same t's and report the same steps, also through ties and along axes.
TEST(OccupancyGrid, TheBranchlessAndTheBranchingWalkAgree) {
  const double res = 0.025;
  const int n[3] = {40, 40, 40};
  const Eigen::Vector3d lo = Eigen::Vector3d::Constant(-0.5);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  std::uniform_int_distribution<int> cell(-20, 20);
  struct Step {
    double t_enter, t_exit;
    int c[3], m[3];
    bool operator==(const Step& o) const {
      return t_enter == o.t_enter && t_exit == o.t_exit && std::equal(c, c + 3, o.c) && std::equal(m, m + 3, o.m);
    }
  };
  std::size_t steps = 0, ties = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    // A third from cell corners along lattice directions (faces crossed at once), some along an
    // axis or a plane, the rest anywhere; some leave the grid.
    Eigen::Vector3d a(u(rng), u(rng), u(rng)), d(u(rng), u(rng), u(rng));
    if (trial % 3 == 0) {
      a = res * Eigen::Vector3d(cell(rng), cell(rng), cell(rng));
      d = Eigen::Vector3d(cell(rng) % 3, cell(rng) % 3, cell(rng) % 3);
      if (d.isZero()) d.x() = 1.0;
    } else if (trial % 3 == 1) {
      d[trial % 2] = 0.0;
    }
    detail::CellWalk w;
    if (!detail::startCellWalk(lo, res, 1.0 / res, n, a, RayDirection(d, res), 0.0, 2.0, Segment::Clip, w)) continue;
    std::vector<Step> with[2];
    for (const bool branchless : {true, false}) {
      std::vector<Step>& out = with[branchless];
      Step last{};
      const auto visit = [&](double te, double tx, int cx, int cy, int cz) {
        last.t_enter = te, last.t_exit = tx, last.c[0] = cx, last.c[1] = cy, last.c[2] = cz;
        out.push_back(last);
        return out.size() < 400;
      };
      const auto moved = [&](int mx, int my, int mz, int, int, int) {
        out.back().m[0] = mx, out.back().m[1] = my, out.back().m[2] = mz;
      };
      if (branchless)
        detail::walkCells<true>(w, n, visit, moved);
      else
        detail::walkCells<false>(w, n, visit, moved);
    }
    ASSERT_EQ(with[true], with[false]) << "trial " << trial;
    steps += with[true].size();
    for (const Step& s : with[true]) ties += s.t_exit == s.t_enter;
  }
  EXPECT_GT(steps, 3000u * 20);
  EXPECT_GT(ties, 1000u);  // faces crossed at one t: the rule that breaks ties is exercised
}

// The cell lookup floors x * (1 / res) instead of x / res where the two cannot floor apart: on
// and around every cell face of a grid it gives the division's cell, also where the product alone
// would not.
TEST(OccupancyGrid, FloorOfQuotientIsTheDivisionsFloorBitForBit) {
  int checked = 0, product_alone_wrong = 0;
  for (const double res : {0.025, 0.05, 0.1, 0.01, 0.3, 1.0 / 3.0}) {
    const double inv = 1.0 / res;
    for (int k = -400; k <= 400; ++k) {
      double x = k * res;
      for (int n = 0; n < 3; ++n) x = std::nextafter(x, -1e300);
      for (int n = 0; n < 7; ++n, x = std::nextafter(x, 1e300)) {
        const double want = std::floor(x / res);
        ASSERT_EQ(detail::floorOfQuotient(x, res, inv), want) << "x = " << x << ", res = " << res;
        product_alone_wrong += std::floor(x * inv) != want;
        ++checked;
      }
      const double mid = (k + 0.5) * res;
      ASSERT_EQ(detail::floorOfQuotient(mid, res, inv), std::floor(mid / res));
    }
  }
  std::cout << "[ measured ] " << checked << " points on or beside a cell face, " << product_alone_wrong
            << " of which x * (1 / res) alone floors into another cell\n";
  EXPECT_GT(product_alone_wrong, 0);  // the guard is what keeps the division's cells
}

TEST(OccupancyGrid, ClipRayToBox) {
  const Box3d box(Eigen::Vector3d(1, -1, -1), Eigen::Vector3d(2, 1, 1));
  double t0, t1;
  ASSERT_TRUE(clipRayToBox(box, {0, 0, 0}, {1, 0, 0}, 0, 10, t0, t1));
  EXPECT_DOUBLE_EQ(t0, 1.0);
  EXPECT_DOUBLE_EQ(t1, 2.0);
  EXPECT_FALSE(clipRayToBox(box, {0, 0, 0}, {-1, 0, 0}, 0, 10, t0, t1));
  EXPECT_FALSE(clipRayToBox(box, {0, 0, 0}, {1, 0, 0}, 0, 0.5, t0, t1));  // too short
  EXPECT_FALSE(clipRayToBox(box, {0, 2, 0}, {1, 0, 0}, 0, 10, t0, t1));   // parallel, outside
}

// Every cell's squared distance to the nearest obstacle against a brute-force search, and the
// same floats whether the lines are split over one thread or several.
TEST(DistanceTransform, IsTheBruteForceSquaredDistanceAtAnyThreadCount) {
  const int nx = 23, ny = 17, nz = 11;
  std::vector<float> grid(std::size_t(nx) * ny * nz, kNoObstacle);
  std::mt19937 rng(5);
  std::vector<std::array<int, 3>> obstacles;
  for (int i = 0; i < 9; ++i) {
    const std::array<int, 3> c{int(rng() % nx), int(rng() % ny), int(rng() % nz)};
    obstacles.push_back(c);
    grid[(std::size_t(c[2]) * ny + c[1]) * nx + c[0]] = 0.f;
  }
  std::vector<float> serial = grid, threaded = grid;
  squaredDistanceTransform(serial, nx, ny, nz, 1);
  squaredDistanceTransform(threaded, nx, ny, nz, 3);
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        int best = 1 << 30;
        for (const auto& o : obstacles)
          best = std::min(best, (x - o[0]) * (x - o[0]) + (y - o[1]) * (y - o[1]) + (z - o[2]) * (z - o[2]));
        const std::size_t i = (std::size_t(z) * ny + y) * nx + x;
        ASSERT_EQ(serial[i], float(best)) << x << " " << y << " " << z;
        ASSERT_EQ(threaded[i], serial[i]);
      }
  // Capped: min(distance, cap) in every cell, and lines far from every obstacle hold the cap.
  for (const float cap : {1.0f, 5.0f, 30.0f}) {
    std::vector<float> capped = grid;
    squaredDistanceTransform(capped, nx, ny, nz, 2, cap);
    std::size_t at_cap = 0;
    for (std::size_t i = 0; i < capped.size(); ++i) {
      ASSERT_EQ(capped[i], std::min(serial[i], cap)) << "cell " << i << " cap " << cap;
      at_cap += capped[i] == cap;
    }
    EXPECT_GT(at_cap, capped.size() / 4) << cap;
  }
}

// The transform that reads only the rows the caller names, over changing obstacles as the
// collision checker keeps its field: each time the capped brute-force distance in every cell, the
// rows it hands back are exactly those with a cell below the cap, and setting those back to the
// cap leaves an empty grid for the next set. A floor (a whole plane of obstacles) is one of them.
TEST(DistanceTransform, ReadsOnlyTheNamedRowsAndNamesTheRowsItLeavesBelowTheCap) {
  const int nx = 29, ny = 19, nz = 13;
  const float cap = 10.0f;
  std::mt19937 rng(11);
  for (const int threads : {1, 3}) {
    std::vector<float> grid(std::size_t(nx) * ny * nz, cap);
    std::vector<char> rows(std::size_t(ny) * nz, 0);
    for (int round = 0; round < 4; ++round) {
      std::vector<std::array<int, 3>> obstacles;
      for (int i = 0; i < 6; ++i) obstacles.push_back({int(rng() % nx), int(rng() % ny), int(rng() % nz)});
      if (round == 2)
        for (int x = 0; x < nx; ++x)
          for (int y = 0; y < ny; ++y) obstacles.push_back({x, y, 4});
      for (const auto& o : obstacles) {
        grid[(std::size_t(o[2]) * ny + o[1]) * nx + o[0]] = 0.f;
        rows[std::size_t(o[2]) * ny + o[1]] = 1;
      }
      squaredDistanceTransform(grid, nx, ny, nz, threads, cap, rows);
      std::size_t near_rows = 0;
      for (int z = 0; z < nz; ++z)
        for (int y = 0; y < ny; ++y) {
          bool near = false;
          for (int x = 0; x < nx; ++x) {
            int best = 1 << 30;
            for (const auto& o : obstacles)
              best = std::min(best, (x - o[0]) * (x - o[0]) + (y - o[1]) * (y - o[1]) + (z - o[2]) * (z - o[2]));
            const float expected = std::min(float(best), cap);
            ASSERT_EQ(grid[(std::size_t(z) * ny + y) * nx + x], expected)
                << x << " " << y << " " << z << " round " << round << " threads " << threads;
            near = near || expected < cap;
          }
          ASSERT_EQ(rows[std::size_t(z) * ny + y] != 0, near) << "row " << y << " " << z << " round " << round;
          near_rows += near;
        }
      EXPECT_GT(near_rows, 0u);
      EXPECT_LT(near_rows, rows.size());
      for (std::size_t r = 0; r < rows.size(); ++r)
        if (rows[r]) std::fill_n(grid.begin() + std::ptrdiff_t(r * nx), nx, cap);
      std::fill(rows.begin(), rows.end(), char(0));
      ASSERT_EQ(std::count(grid.begin(), grid.end(), cap), std::ptrdiff_t(grid.size())) << round;
    }
  }
}

namespace {
// A map of 20^3 cells about the origin: a free slab, a block of one-hit cells, occupied specks;
// unknown (0.5) elsewhere. Returns the box of those cells.
Box3d uniformRegions(WorldModel& map) {
  const double r = map.resolution();
  // The return type is spelled out: `auto` would return an Eigen expression over a dead temporary.
  const auto at = [&](int x, int y, int z) -> Eigen::Vector3d {
    return Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5) * r;
  };
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> cell(-10, 9);
  // A free slab, a block of one-hit cells, occupied specks; unknown (0.5) elsewhere.
  for (int x = -10; x < 10; ++x)
    for (int y = -10; y < 10; ++y)
      for (int z = -10; z < -3; ++z) map.setCell(at(x, y, z), 0.12);
  for (int x = 0; x < 5; ++x)
    for (int y = 0; y < 5; ++y)
      for (int z = 2; z < 6; ++z) map.setCell(at(x, y, z), 0.7);
  for (int i = 0; i < 6; ++i) {
    const int x = cell(rng), y = cell(rng), z = cell(rng);
    map.setCell(at(x, y, z), 0.95);
  }
  map.finishEdits();
  return Box3d(Eigen::Vector3d::Constant(-10 * r), Eigen::Vector3d::Constant(10 * r));
}

// The distance from cell (x, y, z) to the nearest cell of `grid` in [lo, hi) (all three axes)
// whose P differs from its own or exceeds 0.8, by brute force; 0 for such a cell itself.
double nearestUnlike(const OccupancyGrid& grid, int x, int y, int z, int lo, int hi) {
  const float v = grid.at(x, y, z);
  double best = v > 0.8f ? 0.0 : 1e9;
  for (int k = lo; k < hi && best > 0; ++k)
    for (int j = lo; j < hi; ++j)
      for (int i = lo; i < hi; ++i) {
        const float w = grid.at(i, j, k);
        if (w != v || w > 0.8f)
          best = std::min(best, std::sqrt(double((x - i) * (x - i) + (y - j) * (y - j) + (z - k) * (z - k))));
      }
  return best;
}
}  // namespace

// The uniform clearance bounds, from below and to within one cell, every cell's distance to the
// nearest cell of another probability or above the threshold (brute force), at any thread count.
TEST(OccupancyGrid, UniformClearanceBoundsTheDistanceToAnyUnlikeCell) {
  WorldModel map;
  const Box3d region = uniformRegions(map);
  OccupancyGrid one(map, region), two(map, region);
  one.computeUniformClearance(0.8f, 1);
  two.computeUniformClearance(0.8f, 3);
  ASSERT_EQ(one.clearanceKind(), Clearance::Uniform);
  ASSERT_EQ(one.clearance(), two.clearance());
  const int nx = one.nx(), ny = one.ny(), nz = one.nz();
  std::size_t far = 0;
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        const double best = nearestUnlike(one, x, y, z, 0, nx);
        const float c = one.clearance()[one.index(x, y, z)];
        ASSERT_LE(c, best + 1e-6) << x << " " << y << " " << z;        // never leaps into an unlike cell
        ASSERT_GE(c, best - 1.0 - 1e-6) << x << " " << y << " " << z;  // and not much shorter
        far += c >= 4.0f;
      }
  EXPECT_GT(far, std::size_t(nx) * ny * nz / 10);  // room to leap in the free and unknown regions
}

// Both fields at once (the Gaussian's): the occupied clearance as computeClearance() gives it,
// and the uniform one over the target's cells only, grown by a cell, bounding the distance to any
// unlike cell among those (its leaps stay inside them), 0 outside them.
TEST(OccupancyGrid, BothFieldsHoldTheUniformClearanceOverTheTargetsCells) {
  WorldModel map;
  const Box3d region = uniformRegions(map);
  const double r = map.resolution();
  OccupancyGrid both(map, region), occupied(map, region);
  ASSERT_EQ(both.nx(), 20);
  // A box over cells 5 to 14 (from -4.5 to 4.5 cells), so 4 to 15 with the extra cell.
  both.computeClearances(0.8f, Box3d(Eigen::Vector3d::Constant(-4.5 * r), Eigen::Vector3d::Constant(4.5 * r)), 2);
  occupied.computeClearance(0.8f, 1);
  ASSERT_EQ(both.clearanceKind(), Clearance::OccupiedAndUniform);
  EXPECT_EQ(both.clearance(), occupied.clearance());
  EXPECT_EQ(both.uniformClearanceCells(), 12u * 12u * 12u);
  std::size_t far = 0;
  for (int z = 0; z < 20; ++z)
    for (int y = 0; y < 20; ++y)
      for (int x = 0; x < 20; ++x) {
        const int c[3] = {x, y, z};
        const bool inside = x >= 4 && x < 16 && y >= 4 && y < 16 && z >= 4 && z < 16;
        if (!inside) {
          ASSERT_EQ(both.uniformClearanceAt(c), 0.0f) << x << " " << y << " " << z;
          continue;
        }
        const double best = nearestUnlike(both, x, y, z, 4, 16);
        const float u = both.uniformClearanceAt(c);
        ASSERT_LE(u, best + 1e-6) << x << " " << y << " " << z;
        ASSERT_GE(u, best - 1.0 - 1e-6) << x << " " << y << " " << z;
        far += u >= 4.0f;
      }
  EXPECT_GT(far, 12u * 12u * 12u / 20);
  // Another field computed in its place takes the uniform cells with it.
  both.computeClearance(0.8f, 1);
  const int centre[3] = {10, 10, 10};
  EXPECT_EQ(both.uniformClearanceCells(), 0u);
  EXPECT_EQ(both.uniformClearanceAt(centre), 0.0f);
}
