#include "vantage/world_model.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "vantage/distance_transform.hpp"
#include "vantage/errors.hpp"
#include "vantage/io.hpp"
#include "vantage/occupancy_grid.hpp"
#include "vantage/parallel.hpp"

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

void WorldModel::insertCloud(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& origin, int threads) {
  // OctoMap's computeUpdate, with the rays split over threads: each worker collects the keys of
  // its rays; the union is the same whatever the split.
  const octomap::point3d o(float(origin.x()), float(origin.y()), float(origin.z()));
  const double maxrange = options_.max_range_m;
  const std::size_t workers = std::max<std::size_t>(1, std::min<std::size_t>(threads, points.size() / 4096 + 1));
  std::vector<octomap::KeySet> free_sets(workers), occupied_sets(workers);
  const std::size_t chunk = (points.size() + workers - 1) / workers;
  parallelFor(workers, int(workers), [&](std::size_t w0, std::size_t w1) {
    for (std::size_t w = w0; w < w1; ++w) {
      octomap::KeySet& free_cells = free_sets[w];
      octomap::KeySet& occupied_cells = occupied_sets[w];
      octomap::KeyRay ray;
      for (std::size_t i = w * chunk; i < std::min(points.size(), (w + 1) * chunk); ++i) {
        const octomap::point3d p(points[i].x(), points[i].y(), points[i].z());
        if (maxrange < 0.0 || (p - o).norm() <= maxrange) {
          if (tree_->computeRayKeys(o, p, ray)) free_cells.insert(ray.begin(), ray.end());
          octomap::OcTreeKey key;
          if (tree_->coordToKeyChecked(p, key)) occupied_cells.insert(key);
        } else {
          const octomap::point3d end = o + (p - o).normalized() * float(maxrange);
          if (tree_->computeRayKeys(o, end, ray)) free_cells.insert(ray.begin(), ray.end());
        }
      }
    }
  });
  octomap::KeySet& free_cells = free_sets[0];
  octomap::KeySet& occupied_cells = occupied_sets[0];
  for (std::size_t w = 1; w < workers; ++w) {
    free_cells.insert(free_sets[w].begin(), free_sets[w].end());
    occupied_cells.insert(occupied_sets[w].begin(), occupied_sets[w].end());
  }
  for (const auto& k : occupied_cells) free_cells.erase(k);  // occupied wins, as in OctoMap
  for (const auto& k : free_cells) tree_->updateNode(k, false, /*lazy_eval=*/true);
  for (const auto& k : occupied_cells) tree_->updateNode(k, true, /*lazy_eval=*/true);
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

void OccupancyGrid::computeClearance(float occupied) {
  clearance_.resize(p_.size());
  for (std::size_t i = 0; i < p_.size(); ++i) clearance_[i] = p_[i] > occupied ? 0.0f : kNoObstacle;
  squaredDistanceTransform(clearance_, nx_, ny_, nz_);
  for (auto& c : clearance_) c = std::sqrt(c);
}

OccupancyGrid::OccupancyGrid(const WorldModel& map, const Box3d& region) : res_(map.resolution()) {
  revision_ = map.revision();
  long lo[3], n[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = static_cast<long>(std::floor(region.min()[a] / res_));
    const long hi = static_cast<long>(std::ceil(region.max()[a] / res_));
    n[a] = std::max(1L, hi - lo[a]);
    origin_[a] = lo[a] * res_;
  }
  nx_ = static_cast<int>(n[0]);
  ny_ = static_cast<int>(n[1]);
  nz_ = static_cast<int>(n[2]);
  p_.assign(static_cast<std::size_t>(nx_) * ny_ * nz_, 0.5f);
  const octomap::OcTree& tree = map.octree();
  if (tree.size() == 0) return;
  const long offset = static_cast<long>(tree.coordToKey(0.0));  // tree_max_val is protected
  auto key = [&](long i) { return static_cast<octomap::key_type>(i + offset); };
  octomap::OcTreeKey kmin(key(lo[0]), key(lo[1]), key(lo[2]));
  octomap::OcTreeKey kmax(key(lo[0] + n[0] - 1), key(lo[1] + n[1] - 1), key(lo[2] + n[2] - 1));
  for (auto it = tree.begin_leafs_bbx(kmin, kmax), end = tree.end_leafs_bbx(); it != end; ++it) {
    const float p = static_cast<float>(it->getOccupancy());
    // A pruned leaf spans several cells: fill all of them inside the grid.
    const octomap::OcTreeKey k = it.getIndexKey();
    const long span = 1L << (tree.getTreeDepth() - it.getDepth());
    long c0[3], c1[3];
    for (int a = 0; a < 3; ++a) {
      c0[a] = std::max(0L, static_cast<long>(k[a]) - offset - lo[a]);
      c1[a] = std::min(n[a], static_cast<long>(k[a]) - offset - lo[a] + span);
    }
    for (long z = c0[2]; z < c1[2]; ++z)
      for (long y = c0[1]; y < c1[1]; ++y)
        for (long x = c0[0]; x < c1[0]; ++x) p_[index(int(x), int(y), int(z))] = p;
  }
}

}  // namespace vantage
