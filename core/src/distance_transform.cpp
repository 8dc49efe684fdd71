#include "vantage/distance_transform.hpp"

#include <algorithm>
#include <limits>

#include "vantage/parallel.hpp"

namespace vantage {

namespace {
// 1-D squared distance transform of f into d (v, z: work arrays of n and n + 1).
void edt1d(const double* f, int n, double* d, int* v, double* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  auto cross = [&](int q, int p) { return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p)); };
  for (int q = 1; q < n; ++q) {
    double s = cross(q, v[k]);
    while (s <= z[k]) s = cross(q, v[--k]);  // z[0] = -inf ends the loop
    v[++k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    d[q] = double(q - v[k]) * (q - v[k]) + f[v[k]];
  }
}
}  // namespace

void squaredDistanceTransform(std::vector<float>& grid, int nx, int ny, int nz, int threads, float cap) {
  // min(., cap) before and after every pass gives min(distance, cap): a pass's value is a min of
  // (q - p)^2 + f_p, and capping every f_p at the cap changes only terms that end above it.
  if (cap < kNoObstacle)
    for (float& g : grid) g = std::min(g, cap);
  const int n[3] = {nx, ny, nz};
  const int nmax = std::max({nx, ny, nz});
  const std::size_t stride[3] = {1, std::size_t(nx), std::size_t(nx) * std::size_t(ny)};
  const float empty = std::min(cap, kNoObstacle);  // a cell no obstacle is near (within the cap)
  // Which lines of the next pass hold a cell that is not empty: found by one sweep in memory
  // order, so that the strided passes read only those (reading every line along z to find it
  // constant cost more than transforming the few near obstacles).
  std::vector<char> active;
  const auto findActive = [&](int axis) {
    const int u = (axis + 1) % 3;
    active.assign(std::size_t(nx) * ny * nz / std::size_t(n[axis]), 0);
    // Line (i along u, j along w) is active[i + j n[u]]; the sweep splits z (axis 1: its lines
    // are (z, x)) or y (axis 2: (x, y)), so no two workers write the same flag.
    const int outer = axis == 1 ? nz : ny;
    parallelFor(std::size_t(outer), threads, [&](std::size_t begin, std::size_t end) {
      for (std::size_t o = begin; o < end; ++o)
        for (int b = 0; b < (axis == 1 ? ny : nz); ++b) {
          const std::size_t y = axis == 1 ? std::size_t(b) : o, z = axis == 1 ? o : std::size_t(b);
          const float* row = grid.data() + z * stride[2] + y * stride[1];
          for (int x = 0; x < nx; ++x)
            if (row[x] != empty)
              active[axis == 1 ? o + std::size_t(x) * std::size_t(n[u]) : std::size_t(x) + y * std::size_t(nx)] = 1;
        }
    });
  };
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    if (axis > 0) findActive(axis);
    // Every line along `axis` is transformed on its own, so splitting them over threads changes
    // nothing in the result.
    parallelFor(std::size_t(n[u]) * std::size_t(n[w]), threads, [&](std::size_t begin, std::size_t end) {
      const std::size_t m = std::size_t(nmax);
      std::vector<double> f(m), d(m), z(m + 1);
      std::vector<int> v(m);
      for (std::size_t line = begin; line < end; ++line) {
        if (axis > 0 && !active[line]) continue;  // all empty: its own transform
        const std::size_t i = line % std::size_t(n[u]), j = line / std::size_t(n[u]);
        const std::size_t base = i * stride[u] + j * stride[w];
        bool constant = true;
        for (int q = 0; q < n[axis]; ++q) {
          f[q] = grid[base + q * stride[axis]];
          constant = constant && f[q] == f[0];
        }
        // A line of one value is its own transform (each cell's nearest parabola is its own):
        // most lines of the first pass hold no obstacle.
        if (constant) continue;
        edt1d(f.data(), n[axis], d.data(), v.data(), z.data());
        for (int q = 0; q < n[axis]; ++q) grid[base + q * stride[axis]] = std::min(float(d[q]), cap);
      }
    });
  }
}

void squaredDistanceTransform(std::vector<float>& grid, int nx, int ny, int nz, int threads) {
  squaredDistanceTransform(grid, nx, ny, nz, threads, kNoObstacle);
}

}  // namespace vantage
