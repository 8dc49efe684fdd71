#include "vantage/world_model.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "vantage/detail/octomap_ray.hpp"
#include "vantage/distance_transform.hpp"
#include "vantage/errors.hpp"
#include "vantage/io.hpp"
#include "vantage/occupancy_grid.hpp"
#include "vantage/parallel.hpp"
#include "vantage/sparse_occupancy_grid.hpp"

namespace vantage {

namespace {
std::unique_ptr<octomap::OcTree> makeTree(const MapOptions& o) {
  auto tree = std::make_unique<octomap::OcTree>(o.resolution_m);
  tree->setProbHit(o.prob_hit);
  tree->setProbMiss(o.prob_miss);
  tree->setClampingThresMin(o.clamp_min);
  tree->setClampingThresMax(o.clamp_max);
  return tree;
}

// Index range of cells whose centre (i + 0.5) * res lies in [lo, hi].
void centreRange(double lo, double hi, double res, long& i0, long& i1) {
  i0 = static_cast<long>(std::ceil(lo / res - 0.5));
  i1 = static_cast<long>(std::floor(hi / res - 0.5));
}
}  // namespace

WorldModel::WorldModel(const MapOptions& options) : options_(options), tree_(makeTree(options)) {}
WorldModel::~WorldModel() = default;
WorldModel::WorldModel(WorldModel&&) noexcept = default;
WorldModel& WorldModel::operator=(WorldModel&&) noexcept = default;

namespace {

// The cells of a cloud's update as bits over the key box of its rays: every cell a ray visits
// lies in the key box of its two ends (grown by a cell for the DDA's rounding; a key outside it
// is refused and kept apart by the caller). Marking a bit costs a fraction of a hash-set insert
// (which was most of an update), and the same set of cells comes out.
class KeyBitmap {
 public:
  static constexpr std::uint64_t kMaxCells = std::uint64_t(1) << 28;  // 32 MiB a bitmap

  KeyBitmap(const octomap::OcTreeKey& lo, const octomap::OcTreeKey& hi) {
    for (int a = 0; a < 3; ++a) {
      lo_[a] = lo[a];
      n_[a] = std::uint64_t(hi[a]) - lo[a] + 1;
    }
  }
  std::uint64_t cells() const { return n_[0] * n_[1] * n_[2]; }
  void allocate() { bits_.assign((cells() + 63) / 64, 0); }
  bool set(const octomap::OcTreeKey& k) {
    for (int a = 0; a < 3; ++a)
      if (k[a] < lo_[a] || k[a] - lo_[a] >= n_[a]) return false;
    const std::uint64_t i = index(k);
    bits_[i >> 6] |= std::uint64_t(1) << (i & 63);
    return true;
  }
  void merge(const KeyBitmap& o) {
    for (std::size_t w = 0; w < bits_.size(); ++w) bits_[w] |= o.bits_[w];
  }
  void clear(const KeyBitmap& o) {
    for (std::size_t w = 0; w < bits_.size(); ++w) bits_[w] &= ~o.bits_[w];
  }
  template <class Fn>
  void forEach(Fn&& fn) const {
    for (std::size_t w = 0; w < bits_.size(); ++w)
      for (std::uint64_t b = bits_[w]; b; b &= b - 1) {
        std::uint64_t i = std::uint64_t(w) * 64 + std::uint64_t(__builtin_ctzll(b));
        octomap::OcTreeKey k;
        for (int a = 0; a < 3; ++a) {
          k[a] = octomap::key_type(lo_[a] + i % n_[a]);
          i /= n_[a];
        }
        fn(k);
      }
  }

 private:
  std::uint64_t index(const octomap::OcTreeKey& k) const {
    return (std::uint64_t(k[2] - lo_[2]) * n_[1] + std::uint64_t(k[1] - lo_[1])) * n_[0] + std::uint64_t(k[0] - lo_[0]);
  }
  std::uint64_t lo_[3], n_[3];
  std::vector<std::uint64_t> bits_;
};

}  // namespace

void WorldModel::insertCloud(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& origin, int threads) {
  // OctoMap's computeUpdate, with the rays split over threads: each worker marks the cells of
  // its rays; the union is the same whatever the split.
  const octomap::point3d o(float(origin.x()), float(origin.y()), float(origin.z()));
  const double maxrange = options_.max_range_m;
  auto inRange = [&](const octomap::point3d& p) { return maxrange < 0.0 || (p - o).norm() <= maxrange; };
  auto rayEnd = [&](const octomap::point3d& p) { return inRange(p) ? p : o + (p - o).normalized() * float(maxrange); };
  // Every key the update can touch: the origin's and the rays' ends (a hit's own cell is its end).
  octomap::OcTreeKey lo(octomap::key_type(-1), octomap::key_type(-1), octomap::key_type(-1)), hi(0, 0, 0);
  auto extend = [&](const octomap::point3d& p) {
    octomap::OcTreeKey k;
    if (tree_->coordToKeyChecked(p, k))
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], k[a]), hi[a] = std::max(hi[a], k[a]);
  };
  extend(o);
  for (const auto& q : points) extend(rayEnd(octomap::point3d(q.x(), q.y(), q.z())));
  if (lo[0] > hi[0]) lo = hi;  // nothing inside the map: an empty update
  for (int a = 0; a < 3; ++a) {
    if (lo[a] > 0) --lo[a];
    if (hi[a] < std::numeric_limits<octomap::key_type>::max()) ++hi[a];
  }
  KeyBitmap free_cells(lo, hi), occupied_cells(lo, hi);
  const bool dense = free_cells.cells() <= KeyBitmap::kMaxCells;
  const std::size_t workers = std::max<std::size_t>(1, std::min<std::size_t>(threads, points.size() / 4096 + 1));
  std::vector<KeyBitmap> free_bits(workers, free_cells), occupied_bits(workers, occupied_cells);
  // Hash sets when not dense; with a bitmap, free keys a ray's rounding put outside its box.
  std::vector<octomap::KeySet> free_sets(workers), occupied_sets(workers);
  const std::size_t chunk = (points.size() + workers - 1) / workers;
  parallelFor(workers, int(workers), [&](std::size_t w0, std::size_t w1) {
    for (std::size_t w = w0; w < w1; ++w) {
      if (dense) free_bits[w].allocate(), occupied_bits[w].allocate();
      KeyBitmap& bits = free_bits[w];
      octomap::KeySet& keys = free_sets[w];
      for (std::size_t i = w * chunk; i < std::min(points.size(), (w + 1) * chunk); ++i) {
        const octomap::point3d p(points[i].x(), points[i].y(), points[i].z());
        const bool hit = inRange(p);
        if (dense) {
          detail::forEachRayKey(*tree_, o, hit ? p : rayEnd(p), [&](const octomap::OcTreeKey& k) {
            if (!bits.set(k)) keys.insert(k);
          });
        } else {
          detail::forEachRayKey(*tree_, o, hit ? p : rayEnd(p), [&](const octomap::OcTreeKey& k) { keys.insert(k); });
        }
        octomap::OcTreeKey key;
        if (hit && tree_->coordToKeyChecked(p, key)) {
          if (!dense || !occupied_bits[w].set(key)) occupied_sets[w].insert(key);
        }
      }
    }
  });
  auto update = [&](const octomap::OcTreeKey& k, bool occupied) { tree_->updateNode(k, occupied, /*lazy_eval=*/true); };
  // Occupied wins, as in OctoMap. A key is in the bitmaps or in the sets, never both.
  for (std::size_t w = 1; w < workers; ++w) {
    free_sets[0].insert(free_sets[w].begin(), free_sets[w].end());
    occupied_sets[0].insert(occupied_sets[w].begin(), occupied_sets[w].end());
  }
  for (const auto& k : occupied_sets[0]) free_sets[0].erase(k);
  if (dense) {
    for (std::size_t w = 1; w < workers; ++w)
      free_bits[0].merge(free_bits[w]), occupied_bits[0].merge(occupied_bits[w]);
    free_bits[0].clear(occupied_bits[0]);
    free_bits[0].forEach([&](const octomap::OcTreeKey& k) { update(k, false); });
  }
  for (const auto& k : free_sets[0]) update(k, false);
  if (dense) occupied_bits[0].forEach([&](const octomap::OcTreeKey& k) { update(k, true); });
  for (const auto& k : occupied_sets[0]) update(k, true);
  tree_->updateInnerOccupancy();
  tree_->prune();
  ++revision_;
}

void WorldModel::insertCloudReference(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& origin) {
  octomap::Pointcloud pc;
  pc.reserve(points.size());
  for (const auto& p : points) pc.push_back(p.x(), p.y(), p.z());
  tree_->insertPointCloud(pc, octomap::point3d(origin.x(), origin.y(), origin.z()), options_.max_range_m,
                          /*lazy_eval=*/false, /*discretize=*/false);
  ++revision_;
}

void WorldModel::setCell(const Eigen::Vector3d& p, double probability) {
  const double q = std::clamp(probability, options_.clamp_min, options_.clamp_max);
  tree_->setNodeValue(octomap::point3d(p.x(), p.y(), p.z()), float(std::log(q / (1.0 - q))), /*lazy_eval=*/true);
}

void WorldModel::finishEdits() {
  tree_->updateInnerOccupancy();
  ++revision_;
}

double WorldModel::occupancy(const Eigen::Vector3d& p) const {
  const octomap::OcTreeNode* n = tree_->search(p.x(), p.y(), p.z());
  return n ? n->getOccupancy() : 0.5;
}

bool WorldModel::isObserved(const Eigen::Vector3d& p) const { return tree_->search(p.x(), p.y(), p.z()) != nullptr; }

template <class Fn>
static void forEachCellKey(const octomap::OcTree& tree, const Box3d& box, Fn&& fn) {
  const double res = tree.getResolution();
  long lo[3], hi[3];
  for (int a = 0; a < 3; ++a) centreRange(box.min()[a], box.max()[a], res, lo[a], hi[a]);
  const long offset = static_cast<long>(tree.coordToKey(0.0));  // tree_max_val is protected
  for (long z = lo[2]; z <= hi[2]; ++z)
    for (long y = lo[1]; y <= hi[1]; ++y)
      for (long x = lo[0]; x <= hi[0]; ++x)
        fn(octomap::OcTreeKey(static_cast<octomap::key_type>(x + offset), static_cast<octomap::key_type>(y + offset),
                              static_cast<octomap::key_type>(z + offset)));
}

std::size_t WorldModel::countUnknown(const Box3d& box) const {
  std::size_t n = 0;
  forEachCellKey(*tree_, box, [&](const octomap::OcTreeKey& k) { n += tree_->search(k) == nullptr; });
  return n;
}

std::size_t WorldModel::countCells(const Box3d& box) const {
  std::size_t n = 0;
  forEachCellKey(*tree_, box, [&](const octomap::OcTreeKey&) { ++n; });
  return n;
}

std::vector<Eigen::Vector3d> WorldModel::cellCentres(const Box3d& box) const {
  std::vector<Eigen::Vector3d> centres;
  forEachCellKey(*tree_, box, [&](const octomap::OcTreeKey& k) {
    const octomap::point3d p = tree_->keyToCoord(k);
    centres.emplace_back(p.x(), p.y(), p.z());
  });
  return centres;
}

Box3d WorldModel::observedBounds() const {
  if (tree_->size() == 0) return Box3d();
  double x0, y0, z0, x1, y1, z1;
  tree_->getMetricMin(x0, y0, z0);
  tree_->getMetricMax(x1, y1, z1);
  return Box3d(Eigen::Vector3d(x0, y0, z0), Eigen::Vector3d(x1, y1, z1));
}

// OctoMap's writeBinaryConst, less its " done." on stderr after every file (Debian's library is
// built with its debug prints): the same header, then the same node bits.
void WorldModel::writeBinary(std::ostream& s) const {
  s << "# Octomap OcTree binary file\n# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
    << "id " << tree_->getTreeType() << "\nsize " << tree_->size() << "\nres " << tree_->getResolution() << "\ndata\n";
  if (tree_->getRoot()) tree_->writeBinaryNode(s, tree_->getRoot());
}

void WorldModel::saveBinary(const std::string& path) const {
  writeFileAtomicallyVia(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    writeBinary(out);
    out.close();
    if (!out) throw IoError("cannot write map '" + path + "'");
  });
}

WorldModel WorldModel::loadBinary(const std::string& path, const MapOptions& options) {
  std::ifstream probe(path, std::ios::binary);
  if (!probe) throw IoError("cannot open map '" + path + "': no such file or not readable");
  probe.close();
  octomap::OcTree tmp(0.1);
  if (!tmp.readBinary(path)) throw IoError("'" + path + "' is not an OctoMap binary (.bt) file");
  MapOptions o = options;
  o.resolution_m = tmp.getResolution();
  WorldModel m(o);
  if (!m.tree_->readBinary(path)) throw IoError("'" + path + "' is not an OctoMap binary (.bt) file");
  m.revision_ = 1;
  return m;
}

void OccupancyGrid::fillClearance(float occupied, int threads, std::vector<float>& field) const {
  field.resize(p_.size());
  for (std::size_t i = 0; i < p_.size(); ++i) field[i] = p_[i] > occupied ? 0.0f : kNoObstacle;
  squaredDistanceTransform(field, nx_, ny_, nz_, threads);
  for (auto& c : field) c = std::sqrt(c);
}

void OccupancyGrid::fillUniformClearance(float occupied, int threads, const int lo[3], const int n[3],
                                         std::vector<float>& field) const {
  // Seeds: the cells above the threshold and those with a face neighbour of another probability.
  // The nearest cell X whose P differs from a cell C's is a seed: X's neighbour one step towards
  // C (along the axis of the largest offset) is nearer C, so it holds C's P, which is not X's.
  // So the distance to the nearest seed bounds the distance to any cell unlike C from below; in
  // a box of cells, that neighbour lies in the box too, so neighbours outside it need no look.
  field.resize(std::size_t(n[0]) * n[1] * n[2]);
  const int hi[3] = {lo[0] + n[0], lo[1] + n[1], lo[2] + n[2]};
  const std::ptrdiff_t sx = 1, sy = nx_, sz = std::ptrdiff_t(nx_) * ny_;
  parallelFor(std::size_t(n[2]), threads, [&](std::size_t z0, std::size_t z1) {
    for (int z = lo[2] + int(z0); z < lo[2] + int(z1); ++z)
      for (int y = lo[1]; y < lo[1] + n[1]; ++y) {
        std::size_t out = (std::size_t(z - lo[2]) * n[1] + (y - lo[1])) * n[0];
        for (int x = lo[0]; x < lo[0] + n[0]; ++x, ++out) {
          const std::size_t i = index(x, y, z);
          const float v = p_[i];
          const bool seed = v > occupied || (x > lo[0] && p_[i - sx] != v) || (x + 1 < hi[0] && p_[i + sx] != v) ||
                            (y > lo[1] && p_[i - sy] != v) || (y + 1 < hi[1] && p_[i + sy] != v) ||
                            (z > lo[2] && p_[i - sz] != v) || (z + 1 < hi[2] && p_[i + sz] != v);
          field[out] = seed ? 0.0f : kNoObstacle;
        }
      }
  });
  squaredDistanceTransform(field, n[0], n[1], n[2], threads);
  for (auto& c : field) c = std::sqrt(c);
}

void OccupancyGrid::computeClearance(float occupied, int threads) {
  dropUniform();
  fillClearance(occupied, threads, clearance_);
  kind_ = Clearance::Occupied;
}

void OccupancyGrid::computeUniformClearance(float occupied, int threads) {
  dropUniform();
  const int lo[3] = {0, 0, 0}, n[3] = {nx_, ny_, nz_};
  fillUniformClearance(occupied, threads, lo, n, clearance_);
  kind_ = Clearance::Uniform;
}

void OccupancyGrid::computeClearances(float occupied, const Box3d& over, int threads) {
  fillClearance(occupied, threads, clearance_);
  int a[3], b[3];
  cellAt(over.min(), a);
  cellAt(over.max(), b);
  const int n[3] = {nx_, ny_, nz_};
  for (int k = 0; k < 3; ++k) {
    ulo_[k] = std::max(0, a[k] - 1);
    un_[k] = std::min(n[k] - 1, b[k] + 1) - ulo_[k] + 1;
  }
  fillUniformClearance(occupied, threads, ulo_, un_, uniform_);
  kind_ = Clearance::OccupiedAndUniform;
}

namespace {
// The cells of a snapshot over `region`: whole cells of the map from key-aligned `lo`, `n` a side.
void alignRegion(double res, const Box3d& region, long lo[3], long n[3], Eigen::Vector3d& origin) {
  for (int a = 0; a < 3; ++a) {
    lo[a] = static_cast<long>(std::floor(region.min()[a] / res));
    const long hi = static_cast<long>(std::ceil(region.max()[a] / res));
    n[a] = std::max(1L, hi - lo[a]);
    origin[a] = lo[a] * res;
  }
}

// Calls fill(c0, c1, p) for every leaf of `tree` over those cells: [c0, c1) the leaf's cells
// (a pruned leaf spans several) clipped to the snapshot, p its occupancy.
template <class Fill>
void forEachLeafIn(const octomap::OcTree& tree, const long lo[3], const long n[3], Fill&& fill) {
  if (tree.size() == 0) return;
  const long offset = static_cast<long>(tree.coordToKey(0.0));  // tree_max_val is protected
  auto key = [&](long i) { return static_cast<octomap::key_type>(i + offset); };
  octomap::OcTreeKey kmin(key(lo[0]), key(lo[1]), key(lo[2]));
  octomap::OcTreeKey kmax(key(lo[0] + n[0] - 1), key(lo[1] + n[1] - 1), key(lo[2] + n[2] - 1));
  for (auto it = tree.begin_leafs_bbx(kmin, kmax), end = tree.end_leafs_bbx(); it != end; ++it) {
    const octomap::OcTreeKey k = it.getIndexKey();
    const long span = 1L << (tree.getTreeDepth() - it.getDepth());
    long c0[3], c1[3];
    for (int a = 0; a < 3; ++a) {
      c0[a] = std::max(0L, static_cast<long>(k[a]) - offset - lo[a]);
      c1[a] = std::min(n[a], static_cast<long>(k[a]) - offset - lo[a] + span);
    }
    fill(c0, c1, static_cast<float>(it->getOccupancy()));
  }
}
}  // namespace

OccupancyGrid::OccupancyGrid(const WorldModel& map, const Box3d& region)
    : res_(map.resolution()), inv_res_(1.0 / res_) {
  revision_ = map.revision();
  long lo[3], n[3];
  alignRegion(res_, region, lo, n, origin_);
  nx_ = static_cast<int>(n[0]);
  ny_ = static_cast<int>(n[1]);
  nz_ = static_cast<int>(n[2]);
  p_.assign(static_cast<std::size_t>(nx_) * ny_ * nz_, 0.5f);
  forEachLeafIn(map.octree(), lo, n, [&](const long c0[3], const long c1[3], float p) {
    for (long z = c0[2]; z < c1[2]; ++z)
      for (long y = c0[1]; y < c1[1]; ++y)
        for (long x = c0[0]; x < c1[0]; ++x) p_[index(int(x), int(y), int(z))] = p;
  });
}

SparseOccupancyGrid::SparseOccupancyGrid(const WorldModel& map, const Box3d& region)
    : res_(map.resolution()), inv_res_(1.0 / res_) {
  revision_ = map.revision();
  long lo[3], n[3];
  alignRegion(res_, region, lo, n, origin_);
  for (int a = 0; a < 3; ++a)
    if (((n[a] + kBlock - 1) >> kBlockBits) > kMaxBlocksPerAxis)
      throw std::length_error(
          "SparseOccupancyGrid: the region spans " + std::to_string((n[a] + kBlock - 1) >> kBlockBits) +
          " blocks along an axis, more than the " + std::to_string(kMaxBlocksPerAxis) + " its block keys address");
  for (int a = 0; a < 3; ++a) n_[a] = static_cast<int>(n[a]);
  constexpr std::size_t kCells = kBlockCells;
  std::unordered_map<std::uint64_t, std::size_t> offset;  // block key -> its first value in p_
  forEachLeafIn(map.octree(), lo, n, [&](const long c0[3], const long c1[3], float p) {
    // A pruned leaf spans many cells: one block lookup per block it covers, not one per cell.
    for (long bz = c0[2] >> kBlockBits; bz <= (c1[2] - 1) >> kBlockBits; ++bz)
      for (long by = c0[1] >> kBlockBits; by <= (c1[1] - 1) >> kBlockBits; ++by)
        for (long bx = c0[0] >> kBlockBits; bx <= (c1[0] - 1) >> kBlockBits; ++bx) {
          auto [it, fresh] = offset.try_emplace(blockKey(int(bx), int(by), int(bz)), p_.size());
          if (fresh) p_.resize(p_.size() + kCells, 0.5f);
          float* b = p_.data() + it->second;
          for (long z = std::max(c0[2], bz << kBlockBits); z < std::min(c1[2], (bz + 1) << kBlockBits); ++z)
            for (long y = std::max(c0[1], by << kBlockBits); y < std::min(c1[1], (by + 1) << kBlockBits); ++y)
              for (long x = std::max(c0[0], bx << kBlockBits); x < std::min(c1[0], (bx + 1) << kBlockBits); ++x)
                b[inBlock(int(x), int(y), int(z))] = p;
        }
  });
  // The blocks of one value keep it alone; the others' values move to a vector of their own.
  std::vector<Slot> filled;
  filled.reserve(offset.size());
  std::vector<float> kept;
  for (const auto& [key, first] : offset) {
    const float* b = p_.data() + first;
    if (std::all_of(b, b + kCells, [&](float p) { return p == b[0]; })) {
      filled.push_back({key, kOneValue, b[0]});
      continue;
    }
    filled.push_back({key, std::uint32_t(kept.size() / kCells), std::numeric_limits<float>::quiet_NaN()});
    kept.insert(kept.end(), b, b + kCells);
  }
  p_ = std::move(kept);
  blocks_ = filled.size();
  for (int a = 0; a < 3; ++a) nb_[a] = (n_[a] + kBlock - 1) >> kBlockBits;
  known_.assign((std::size_t(nb_[0]) * nb_[1] * nb_[2] + 63) / 64, 0);
  for (const Slot& f : filled) {
    const int bx = int(f.key >> 42), by = int((f.key >> 21) & ((1u << 21) - 1)), bz = int(f.key & ((1u << 21) - 1));
    const std::size_t i = (std::size_t(bz) * nb_[1] + std::size_t(by)) * nb_[0] + std::size_t(bx);
    known_[i >> 6] |= std::uint64_t(1) << (i & 63);
  }
  int bits = 1;
  while ((std::size_t(1) << bits) < 2 * filled.size()) ++bits;
  slots_.assign(std::size_t(1) << bits, Slot{kEmptyKey, 0, 0.0f});
  mask_ = slots_.size() - 1;
  shift_ = 64 - bits;
  for (const Slot& f : filled) {
    std::size_t i = slotOf(f.key);
    while (slots_[i].key != kEmptyKey) i = (i + 1) & mask_;
    slots_[i] = f;
  }
}

float SparseOccupancyGrid::at(int ix, int iy, int iz) const {
  const BlockRef b = block(ix >> kBlockBits, iy >> kBlockBits, iz >> kBlockBits);
  return b.p ? b.p[inBlock(ix, iy, iz)] : b.value;
}

}  // namespace vantage
