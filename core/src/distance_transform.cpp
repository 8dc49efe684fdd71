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

// The cells of a line below the cap, as the pass before found them: [lo, hi], empty if lo > hi.
struct Span {
  int lo = std::numeric_limits<int>::max(), hi = -1;
  void add(int q) { lo = std::min(lo, q), hi = std::max(hi, q); }
};

// The three passes, each over only the lines along its axis that hold a cell below the cap, and
// of each only the part within the cap's reach of those cells: a cell p below the cap changes
// only the cells q with (q - p)^2 < cap, and the others hold the cap before and after. A pass
// records the spans of the next one's lines as it writes its own, so the grid is read whole at
// most once, by the first pass, and not at all where `rows_in` names the rows (along x) to read.
// `rows_out` gets the rows left with a cell below the cap. Every line is transformed on its own,
// so the split over threads changes nothing in the result.
void transform(std::vector<float>& grid, int nx, int ny, int nz, int threads, float cap, const char* rows_in,
               char* rows_out) {
  const int nmax = std::max({nx, ny, nz});
  const std::size_t stride[3] = {1, std::size_t(nx), std::size_t(nx) * std::size_t(ny)};
  const float empty = std::min(cap, kNoObstacle);  // a cell no obstacle is near (within the cap)
  // The reach: (r + 1)^2 >= cap, or the whole line without a cap.
  int reach = nmax;
  if (cap < kNoObstacle) {
    reach = 0;
    while (reach < nmax && double(reach + 1) * (reach + 1) < double(cap)) ++reach;
  }
  // The spans of the lines along y ([z + x nz]) and along z ([x + y nx]). Each pass splits its
  // lines by the coordinate the next pass's spans are kept under (z, x, y), so no two workers
  // write one span.
  std::vector<Span> along_y(std::size_t(nz) * nx), along_z(std::size_t(nx) * ny);
  struct Scratch {
    std::vector<double> f, d, z;
    std::vector<int> v;
    explicit Scratch(std::size_t m) : f(m), d(m), z(m + 1), v(m) {}
  };
  // Cells [first, last] of a line (base + q * step), read capped (a part of one value is its own
  // transform: each cell's nearest parabola is its own), then mark(q) for each left below the cap.
  const auto part = [&](Scratch& s, std::size_t base, std::size_t step, int first, int last, auto&& mark) {
    const int len = last - first + 1;
    bool constant = true, capped = false;
    for (int q = 0; q < len; ++q) {
      const float g = grid[base + std::size_t(first + q) * step];
      capped = capped || g > cap;
      s.f[std::size_t(q)] = std::min(g, cap);
      constant = constant && s.f[std::size_t(q)] == s.f[0];
    }
    if (constant) {
      if (capped)
        for (int q = first; q <= last; ++q) grid[base + std::size_t(q) * step] = float(s.f[0]);
      if (float(s.f[0]) != empty)
        for (int q = first; q <= last; ++q) mark(q);
      return;
    }
    edt1d(s.f.data(), len, s.d.data(), s.v.data(), s.z.data());
    for (int q = 0; q < len; ++q) {
      const float out = std::min(float(s.d[std::size_t(q)]), cap);
      grid[base + std::size_t(first + q) * step] = out;
      if (out != empty) mark(first + q);
    }
  };
  // A span's part of a line of length len, grown by the reach.
  const auto reached = [&](const Span& span, int len, int& first, int& last) {
    if (span.lo > span.hi) return false;  // all empty: its own transform
    first = std::max(0, span.lo - reach);
    last = std::min(len - 1, span.hi + reach);
    return true;
  };
  // Along x, whole rows: the rows of each z on one worker.
  parallelFor(std::size_t(nz), threads, [&](std::size_t begin, std::size_t end) {
    Scratch s{std::size_t(nmax)};
    for (std::size_t z = begin; z < end; ++z)
      for (std::size_t y = 0; y < std::size_t(ny); ++y) {
        if (rows_in && !rows_in[y + z * std::size_t(ny)]) continue;
        part(s, z * stride[2] + y * stride[1], stride[0], 0, nx - 1,
             [&](int x) { along_y[z + std::size_t(x) * std::size_t(nz)].add(int(y)); });
      }
  });
  // Along y: the lines of each x on one worker.
  parallelFor(std::size_t(nx), threads, [&](std::size_t begin, std::size_t end) {
    Scratch s{std::size_t(nmax)};
    int first = 0, last = 0;
    for (std::size_t x = begin; x < end; ++x)
      for (std::size_t z = 0; z < std::size_t(nz); ++z)
        if (reached(along_y[z + x * std::size_t(nz)], ny, first, last))
          part(s, z * stride[2] + x, stride[1], first, last,
               [&](int y) { along_z[x + std::size_t(y) * std::size_t(nx)].add(int(z)); });
  });
  if (rows_out) std::fill_n(rows_out, std::size_t(ny) * nz, char(0));
  // Along z: the lines of each y on one worker.
  parallelFor(std::size_t(ny), threads, [&](std::size_t begin, std::size_t end) {
    Scratch s{std::size_t(nmax)};
    int first = 0, last = 0;
    for (std::size_t y = begin; y < end; ++y)
      for (std::size_t x = 0; x < std::size_t(nx); ++x)
        if (reached(along_z[x + y * std::size_t(nx)], nz, first, last))
          part(s, y * stride[1] + x, stride[2], first, last, [&](int z) {
            if (rows_out) rows_out[y + std::size_t(z) * std::size_t(ny)] = 1;
          });
  });
}
}  // namespace

void squaredDistanceTransform(std::vector<float>& grid, int nx, int ny, int nz, int threads, float cap) {
  transform(grid, nx, ny, nz, threads, cap, nullptr, nullptr);
}

void squaredDistanceTransform(std::vector<float>& grid, int nx, int ny, int nz, int threads) {
  transform(grid, nx, ny, nz, threads, kNoObstacle, nullptr, nullptr);
}

void squaredDistanceTransform(std::vector<float>& grid, int nx, int ny, int nz, int threads, float cap,
                              std::vector<char>& rows) {
  transform(grid, nx, ny, nz, threads, cap, rows.data(), rows.data());
}

}  // namespace vantage
