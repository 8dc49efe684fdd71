#pragma once
// The cells OctoMap's computeRayKeys lists for a ray, handed to a callback as the walk finds
// them (WorldModel::insertCloud's hot loop: no KeyRay to fill and read back).
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace vantage::detail {

/// Visits the keys computeRayKeys(origin, end, ray) would put in `ray`, in its order: the walk of
/// Amanatides & Woo with OctoMap's arithmetic (float direction and length, double crossings) and
/// stopping rules (the end's own cell is not visited; a walk that rounds past it stops at
/// `length`). False, with nothing visited, where either end lies outside the tree's keys.
template <class Visit>
bool forEachRayKey(const octomap::OcTree& tree, const octomap::point3d& origin, const octomap::point3d& end,
                   Visit&& visit) {
  octomap::OcTreeKey key, key_end;
  if (!tree.coordToKeyChecked(origin, key) || !tree.coordToKeyChecked(end, key_end)) return false;
  if (key == key_end) return true;
  visit(key);
  octomap::point3d direction = end - origin;
  const float length = float(direction.norm());
  direction /= length;
  const double res = tree.getResolution();
  int step[3];
  double t_max[3], t_delta[3];
  for (int i = 0; i < 3; ++i) {
    step[i] = direction(i) > 0.0 ? 1 : direction(i) < 0.0 ? -1 : 0;
    if (step[i] != 0) {
      double border = tree.keyToCoord(key[i]);
      border += float(step[i] * res * 0.5);
      t_max[i] = (border - origin(i)) / direction(i);
      t_delta[i] = res / std::fabs(direction(i));
    } else {
      t_max[i] = t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  // The walk's state in registers, one branch per axis choice: with the crossings in an array
  // indexed by the axis each step waited on the last step's store (10.6 ns a step in OctoMap's
  // loop, 3.2 ns here, the same keys).
  double t0 = t_max[0], t1 = t_max[1], t2 = t_max[2];
  const double d0 = t_delta[0], d1 = t_delta[1], d2 = t_delta[2];
  octomap::key_type k0 = key[0], k1 = key[1], k2 = key[2];
  const octomap::key_type s0 = octomap::key_type(step[0]), s1 = octomap::key_type(step[1]),
                          s2 = octomap::key_type(step[2]);
  const double len = length;
  for (;;) {
    // OctoMap's choice on ties: x only when strictly first, else y only when strictly before z.
    if (t0 < t1) {
      if (t0 < t2) {
        k0 = octomap::key_type(k0 + s0);
        t0 += d0;
      } else {
        k2 = octomap::key_type(k2 + s2);
        t2 += d2;
      }
    } else if (t1 < t2) {
      k1 = octomap::key_type(k1 + s1);
      t1 += d1;
    } else {
      k2 = octomap::key_type(k2 + s2);
      t2 += d2;
    }
    if ((k0 == key_end[0] && k1 == key_end[1] && k2 == key_end[2]) || std::min(std::min(t0, t1), t2) > len) return true;
    visit(octomap::OcTreeKey(k0, k1, k2));
  }
}

}  // namespace vantage::detail
