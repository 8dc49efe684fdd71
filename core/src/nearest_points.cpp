#include "vantage/nearest_points.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace vantage {

namespace {
// At most this many cells a kept point: the offsets' memory stays below the points' own.
constexpr double kCellsPerPoint = 2.0;

bool finite(const float* p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

// nanoflann's L2_Simple_Adaptor::evalMetric: query minus point, squared, added from zero in order.
inline float squaredDistance(float qx, float qy, float qz, const float* p) {
  float s = 0.0f;
  const float dx = qx - p[0];
  s += dx * dx;
  const float dy = qy - p[1];
  s += dy * dy;
  const float dz = qz - p[2];
  s += dz * dz;
  return s;
}

}  // namespace

NearestPoints::NearestPoints(const float* xyz, std::size_t n, std::size_t stride, std::size_t k_hint, double cell_m) {
  std::vector<std::size_t> kept;
  kept.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (finite(xyz + i * stride)) kept.push_back(i);
  if (kept.empty()) return;
  if (kept.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("NearestPoints: more than 2^32 points");
  double hi[3];
  for (int a = 0; a < 3; ++a) lo_[a] = hi[a] = xyz[kept[0] * stride + std::size_t(a)];
  for (std::size_t i : kept)
    for (int a = 0; a < 3; ++a) {
      lo_[a] = std::min(lo_[a], double(xyz[i * stride + std::size_t(a)]));
      hi[a] = std::max(hi[a], double(xyz[i * stride + std::size_t(a)]));
    }
  const double count = double(kept.size());
  const double max_cells = std::max(1.0, kCellsPerPoint * count);
  const auto cells = [&](double h) {
    double c = 1;
    for (int a = 0; a < 3; ++a) c *= std::floor((hi[a] - lo_[a]) / h) + 1;
    return c;
  };
  // Widened by quarters until the cells fit their budget.
  const auto fit = [&](double h) {
    for (int tries = 0; tries < 64 && !(cells(h) <= max_cells); ++tries) h *= 1.25;
    return h;
  };
  const double extent = std::max({hi[0] - lo_[0], hi[1] - lo_[1], hi[2] - lo_[2]});
  double h = cell_m > 0 ? cell_m : extent > 0 ? extent / std::cbrt(count) : 1.0;
  h = fit(h);
  if (!(cell_m > 0) && extent > 0) {
    // On a surface a cell holds points in proportion to its width squared: a few rounds from
    // the volume's guess toward k_hint / 2 points an occupied cell.
    const double want = std::max(1.0, double(k_hint) / 2);
    std::vector<char> seen;
    for (int round = 0; round < 4; ++round) {
      cell_ = h;  // cellIndex()'s grid
      for (int a = 0; a < 3; ++a) n_[a] = long(std::floor((hi[a] - lo_[a]) / h)) + 1;
      seen.assign(std::size_t(n_[0] * n_[1] * n_[2]), 0);
      std::size_t occupied = 0;
      for (std::size_t i : kept) {
        double c[3];
        for (int a = 0; a < 3; ++a) c[a] = xyz[i * stride + std::size_t(a)];
        char& s = seen[cellIndex(c)];
        occupied += s == 0;
        s = 1;
      }
      const double per_cell = count / double(occupied);
      if (per_cell > want / 2.5 && per_cell < want * 2.5) break;
      const double next = fit(h * std::clamp(std::sqrt(want / per_cell), 0.5, 2.0));
      if (next == h) break;
      h = next;
    }
  }
  cell_ = h;
  for (int a = 0; a < 3; ++a) n_[a] = long(std::floor((hi[a] - lo_[a]) / h)) + 1;
  // A counting sort of the points by cell.
  first_.assign(std::size_t(n_[0] * n_[1] * n_[2]) + 1, 0);
  std::vector<std::size_t> cell_of(kept.size());
  for (std::size_t j = 0; j < kept.size(); ++j) {
    double c[3];
    for (int a = 0; a < 3; ++a) c[a] = xyz[kept[j] * stride + std::size_t(a)];
    cell_of[j] = cellIndex(c);
    ++first_[cell_of[j] + 1];
  }
  for (std::size_t k = 1; k < first_.size(); ++k) first_[k] += first_[k - 1];
  points_.resize(3 * kept.size());
  std::vector<std::uint32_t> next(first_.begin(), first_.end() - 1);
  for (std::size_t j = 0; j < kept.size(); ++j) {
    float* to = &points_[3 * std::size_t(next[cell_of[j]]++)];
    for (int a = 0; a < 3; ++a) to[a] = xyz[kept[j] * stride + std::size_t(a)];
  }
}

long NearestPoints::cellAlong(int axis, double x) const {
  // Clamped before the conversion: a coordinate far outside (or an infinite reach) has no long.
  return long(std::clamp(std::floor((x - lo_[axis]) / cell_), 0.0, double(n_[axis] - 1)));
}

std::size_t NearestPoints::cellIndex(const double c[3]) const {
  long i[3];
  for (int a = 0; a < 3; ++a) i[a] = cellAlong(a, c[a]);
  return std::size_t((i[2] * n_[1] + i[1]) * n_[0] + i[0]);
}

bool NearestPoints::nearest(const float* q, std::size_t k, std::vector<float>& d2, std::size_t max_rings) const {
  d2.clear();
  if (k == 0 || points_.empty() || !finite(q)) return true;
  long c[3];
  for (int a = 0; a < 3; ++a) c[a] = cellAlong(a, q[a]);
  // The k nearest so far, ascending, in d2's room; a point is taken below the k-th (below the
  // largest float while fewer are found), by insertion from the back.
  d2.resize(k);
  float* const best = d2.data();
  std::size_t count = 0;
  float worst = std::numeric_limits<float>::max();
  const float qx = q[0], qy = q[1], qz = q[2];
  const float* const points = points_.data();
  const std::uint32_t* const first = first_.data();
  // Points of cells x0..x1 of row (y, z).
  const auto scan = [&](long x0, long x1, long y, long z) {
    const std::size_t row = std::size_t((z * n_[1] + y) * n_[0]);
    const float* p = points + 3 * std::size_t(first[row + std::size_t(x0)]);
    const float* const end = points + 3 * std::size_t(first[row + std::size_t(x1) + 1]);
    for (; p != end; p += 3) {
      const float s = squaredDistance(qx, qy, qz, p);
      if (!(s < worst)) continue;
      std::size_t j = count < k ? count++ : k - 1;
      for (; j > 0 && best[j - 1] > s; --j) best[j] = best[j - 1];
      best[j] = s;
      if (count == k) worst = best[k - 1];
    }
  };
  for (long r = 0;; ++r) {
    if (std::size_t(r) > max_rings) {
      d2.clear();
      return false;
    }
    const long z0 = std::max(0L, c[2] - r), z1 = std::min(n_[2] - 1, c[2] + r);
    const long y0 = std::max(0L, c[1] - r), y1 = std::min(n_[1] - 1, c[1] + r);
    const long x0 = std::max(0L, c[0] - r), x1 = std::min(n_[0] - 1, c[0] + r);
    // The shell of the cube of cells within r of the query's: whole rows on its two z and two y
    // faces, the two x ends of the rows between.
    for (long z = z0; z <= z1; ++z)
      for (long y = y0; y <= y1; ++y) {
        if (std::abs(z - c[2]) == r || std::abs(y - c[1]) == r) {
          scan(x0, x1, y, z);
        } else {
          if (c[0] - r >= 0) scan(c[0] - r, c[0] - r, y, z);
          if (r > 0 && c[0] + r < n_[0]) scan(c[0] + r, c[0] + r, y, z);
        }
      }
    // How near a point outside the cube can lie: the nearest of the cube's faces that are not the
    // grid's own (no point lies beyond those).
    double bound = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (c[a] - r > 0) bound = std::min(bound, double(q[a]) - (lo_[a] + double(c[a] - r) * cell_));
      if (c[a] + r < n_[a] - 1) bound = std::min(bound, lo_[a] + double(c[a] + r + 1) * cell_ - double(q[a]));
    }
    if (bound == std::numeric_limits<double>::infinity()) break;  // every cell scanned
    // With a margin over the floats' rounding of distances and of which cell a point fell in.
    if (count == k && bound > 0 && double(worst) <= bound * bound * (1 - 1e-5)) break;
  }
  d2.resize(count);
  return true;
}

bool NearestPoints::within(const float* q, double radius) const {
  if (points_.empty() || !finite(q) || !(radius >= 0)) return false;
  // The cells of the cube within the radius of q, grown by a margin over the floats' rounding of
  // the distances (relative) and of the coordinates (absolute, a few of their last places).
  long c0[3], c1[3];
  for (int a = 0; a < 3; ++a) {
    const double reach = radius * (1 + 1e-4) + 1e-6 * (1 + std::abs(double(q[a])));
    c0[a] = cellAlong(a, double(q[a]) - reach);
    c1[a] = cellAlong(a, double(q[a]) + reach);
  }
  const float qx = q[0], qy = q[1], qz = q[2];
  for (long z = c0[2]; z <= c1[2]; ++z)
    for (long y = c0[1]; y <= c1[1]; ++y) {
      const std::size_t row = std::size_t((z * n_[1] + y) * n_[0]);
      const float* p = points_.data() + 3 * std::size_t(first_[row + std::size_t(c0[0])]);
      const float* const end = points_.data() + 3 * std::size_t(first_[row + std::size_t(c1[0]) + 1]);
      for (; p != end; p += 3) {
        if (std::sqrt(double(squaredDistance(qx, qy, qz, p))) <= radius) return true;
      }
    }
  return false;
}

}  // namespace vantage
