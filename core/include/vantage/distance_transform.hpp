#pragma once
// Exact Euclidean distance transform of a dense 3-D grid (Felzenszwalb & Huttenlocher's separable
// lower-envelope algorithm: three 1-D passes, linear in the number of cells).
#include <vector>

namespace vantage {

/// "No obstacle": large but finite, so that the parabola intersections stay exact.
constexpr float kNoObstacle = 1e12f;

/// In place: `grid` (x fastest, then y, then z; nx * ny * nz cells) holds 0 at obstacle cells
/// and kNoObstacle elsewhere; afterwards each cell holds its squared distance, in cells, to the
/// nearest obstacle cell (centre to centre), or about kNoObstacle when there is none. The same
/// result at any thread count.
///
/// With `cap` (an integer number of squared cells), each cell holds min(its squared distance,
/// cap) exactly — what a caller that only asks "nearer than sqrt(cap) cells?" needs. Far from
/// every obstacle whole lines then hold the cap and are left alone, so the cost follows the
/// cells near obstacles rather than the grid.
void squaredDistanceTransform(std::vector<float>& grid, int nx, int ny, int nz, int threads, float cap);

/// The capped transform of a grid that is empty (min(cap, kNoObstacle)) outside the rows along x
/// that `rows` (ny * nz flags, [y + z * ny]) marks, reading only those. Afterwards `rows` marks
/// the rows that hold a cell below the cap: setting those back to empty gives an empty grid
/// again, so a caller that transforms a changing set of obstacles touches only the cells near
/// them, never the whole grid.
void squaredDistanceTransform(std::vector<float>& grid, int nx, int ny, int nz, int threads, float cap,
                              std::vector<char>& rows);
void squaredDistanceTransform(std::vector<float>& grid, int nx, int ny, int nz, int threads = 1);

}  // namespace vantage
