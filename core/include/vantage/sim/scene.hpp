#pragma once
// Ground-truth scenes for simulation: triangle meshes in the world frame, built in or from files.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "vantage/geometry.hpp"
#include "vantage/parameters.hpp"
#include "vantage/target_volume.hpp"

namespace vantage::sim {

struct Mesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;

  void append(const Mesh& other);
  Box3d bounds() const;
  double area() const;
};

// Procedural primitives, centred at the origin, z up.
Mesh makeBox(const Eigen::Vector3d& size_m);
/// Open or closed cylinder of radius r and height h (z in [-h/2, h/2]).
Mesh makeCylinder(double radius_m, double height_m, int segments, bool bottom_cap = true, bool top_cap = true);
/// Cone (frustum) from radius r0 at z = 0 to r1 at z = h.
Mesh makeCone(double r0_m, double r1_m, double height_m, int segments);
Mesh makeSphere(double radius_m, int segments);
Mesh transformed(const Mesh& mesh, const Pose& T, double scale = 1.0);
Mesh transformed(const Mesh& mesh, const Pose& T, const Eigen::Vector3d& scale);

/// Loads PLY, OBJ, OFF, STL (and the other formats Assimp reads). Throws IoError naming the file
/// when it is missing, unreadable, or holds no triangles.
Mesh loadMesh(const std::string& path);

struct SceneObject {
  std::string name;
  Mesh mesh;  ///< world frame
  bool is_target = false;
};

class Scene {
 public:
  Scene();
  ~Scene();
  Scene(Scene&&) noexcept;
  Scene& operator=(Scene&&) noexcept;

  void add(SceneObject object);
  const std::vector<SceneObject>& objects() const { return objects_; }
  /// The target's mesh (empty when the scene has no target object).
  const Mesh& targetMesh() const;
  /// Rough pose and size of the target (bounding cylinder), as an operator would give it.
  TargetObject target;
  std::string name;
  Box3d workspace;  ///< where the UAV may fly

  /// Distance t along origin + t * dir (dir need not be unit) to the first surface, or < 0.
  /// Thread-safe once built; build() is called lazily.
  double intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_max) const;
  /// intersect() for `count` rays from one origin, into t[0..count): the same distances, cast in
  /// packets of 8 (Embree's packet kernels take coherent rays 1.5 times faster).
  void intersectFan(const Eigen::Vector3d& origin, const Eigen::Vector3d* dirs, std::size_t count, double t_max,
                    double* t) const;
  /// Whether `p` lies inside a solid the objects' closed meshes enclose: the faces a ray from `p`
  /// crosses, each counted +1 or -1 by the side it leaves through, do not cancel (a winding number,
  /// so overlapping closed parts enclose their union). Meaningless for an open mesh
  /// (evaluation.hpp, isClosedSurface). Thread-safe once built.
  bool encloses(const Eigen::Vector3d& p) const;
  /// Distance from `p` to the nearest surface of any object when under `max_m`, else infinity.
  /// Exact (point to triangle), thread-safe once built.
  double distanceToSurface(const Eigen::Vector3f& p, double max_m) const;
  /// Builds the ray-casting BVH (Embree) now; further add() calls invalidate it.
  void build() const;

 private:
  struct Bvh;
  std::vector<SceneObject> objects_;
  mutable std::unique_ptr<Bvh> bvh_;
};

/// Names of the built-in scenes and of the cage's objects.
const std::vector<std::string>& builtinScenes();
const std::vector<std::string>& cageObjects();
/// thesis_validation: the §5.2.1 cylinder (r 0.1, h 0.2) on a stand at (0, 0, 1.0) in an open room.
/// cage: the 3 x 3 x 3 m cage with its podium and one of the Table 5.4 objects.
/// `object_mesh` (optional) replaces the procedural target by a mesh scaled to its rough size.
Scene makeBuiltinScene(const std::string& name, const std::string& object = "", const std::string& object_mesh = "",
                       bool object_mesh_y_up = false);
/// A scene file (YAML): workspace, objects with shape or mesh, pose, scale, and which is the target.
Scene loadSceneFile(const std::string& path);

/// The top level of a scene file (besides `objects`).
struct SceneFileConfig {
  Eigen::Vector3d workspace_min{-1.5, -1.5, 0.1};
  Eigen::Vector3d workspace_max{1.5, 1.5, 2.9};
  bool floor = true;
  static void declareParameters(ParamBinder<SceneFileConfig>& p);
};
/// One entry of a scene file's `objects`.
struct SceneObjectConfig {
  std::string name = "object";
  std::string shape = "mesh";
  std::string mesh;
  bool y_up = false;
  Eigen::Vector3d size{0.2, 0.2, 0.2};
  double scale = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw_deg = 0.0;
  bool target = false;
  static void declareParameters(ParamBinder<SceneObjectConfig>& p);
};

}  // namespace vantage::sim
