#include "vantage/sim/scene.hpp"

#include <embree3/rtcore.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "vantage/config.hpp"
#include "vantage/errors.hpp"
#include "vantage/yaml_file.hpp"

namespace vantage::sim {

struct Scene::Bvh {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<const Mesh*> meshes;  // by Embree geometry id
  ~Bvh() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

Scene::Scene() = default;
Scene::~Scene() = default;
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;

void Scene::add(SceneObject object) {
  objects_.push_back(std::move(object));
  bvh_.reset();
}

const Mesh& Scene::targetMesh() const {
  static const Mesh kEmpty;
  for (const auto& o : objects_)
    if (o.is_target) return o.mesh;
  return kEmpty;
}

void Scene::build() const {
  auto bvh = std::make_unique<Bvh>();
  bvh->device = rtcNewDevice("threads=1");
  if (!bvh->device) throw Error("Embree: cannot create a device");
  bvh->scene = rtcNewScene(bvh->device);
  for (const auto& o : objects_) {
    if (o.mesh.triangles.empty()) continue;
    RTCGeometry g = rtcNewGeometry(bvh->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), o.mesh.vertices.size()));
    for (std::size_t i = 0; i < o.mesh.vertices.size(); ++i)
      for (int k = 0; k < 3; ++k) v[3 * i + k] = o.mesh.vertices[i][k];
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), o.mesh.triangles.size()));
    for (std::size_t i = 0; i < o.mesh.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) idx[3 * i + k] = static_cast<unsigned>(o.mesh.triangles[i][k]);
    rtcCommitGeometry(g);
    bvh->meshes.push_back(&o.mesh);
    rtcAttachGeometryByID(bvh->scene, g, unsigned(bvh->meshes.size() - 1));
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(bvh->scene);
  bvh_ = std::move(bvh);
}

namespace {
// One ray's first hit beyond t_near and under t_far; geomID is invalid without one.
RTCRayHit castOne(RTCScene scene, const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float t_near,
                  float t_far) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = origin.x();
  rh.ray.org_y = origin.y();
  rh.ray.org_z = origin.z();
  rh.ray.dir_x = dir.x();
  rh.ray.dir_y = dir.y();
  rh.ray.dir_z = dir.z();
  rh.ray.tnear = t_near;
  rh.ray.tfar = t_far;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.flags = 0;
  rh.ray.time = 0.f;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene, &ctx, &rh);
  return rh;
}
}  // namespace

double Scene::intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_max) const {
  if (!bvh_) build();
  const RTCRayHit rh = castOne(bvh_->scene, origin.cast<float>(), dir.cast<float>(), 0.f, float(t_max));
  return rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? -1.0 : double(rh.ray.tfar);
}

bool Scene::encloses(const Eigen::Vector3d& p) const {
  if (!bvh_) build();
  // Off every axis, so that a ray along a grid of cell centres does not run along faces or edges.
  const Eigen::Vector3f dir = Eigen::Vector3f(0.3141f, 0.2718f, 0.9093f).normalized();
  int winding = 0;
  float t_near = 0.f;
  for (int hits = 0; hits < 100000; ++hits) {
    const RTCRayHit rh = castOne(bvh_->scene, p.cast<float>(), dir, t_near, std::numeric_limits<float>::infinity());
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) break;
    // The face's own winding, not Embree's normal convention, says which side is outside.
    const Mesh& m = *bvh_->meshes[rh.hit.geomID];
    const Eigen::Vector3i& tri = m.triangles[rh.hit.primID];
    const Eigen::Vector3f n = (m.vertices[tri[1]] - m.vertices[tri[0]]).cross(m.vertices[tri[2]] - m.vertices[tri[0]]);
    winding += n.dot(dir) > 0.f ? 1 : -1;
    t_near = std::nextafter(rh.ray.tfar, std::numeric_limits<float>::infinity());
  }
  return winding != 0;
}

void Scene::intersectFan(const Eigen::Vector3d& origin, const Eigen::Vector3d* dirs, std::size_t count, double t_max,
                         double* t) const {
  if (!bvh_) build();
  constexpr std::size_t kLanes = 8;
  for (std::size_t first = 0; first < count; first += kLanes) {
    const std::size_t lanes = std::min(kLanes, count - first);
    alignas(32) int valid[kLanes];
    alignas(32) RTCRayHit8 rh;
    for (std::size_t l = 0; l < kLanes; ++l) {
      // A lane past the end repeats the last ray, masked off.
      const Eigen::Vector3d& d = dirs[first + std::min(l, lanes - 1)];
      valid[l] = l < lanes ? -1 : 0;
      rh.ray.org_x[l] = float(origin.x());
      rh.ray.org_y[l] = float(origin.y());
      rh.ray.org_z[l] = float(origin.z());
      rh.ray.dir_x[l] = float(d.x());
      rh.ray.dir_y[l] = float(d.y());
      rh.ray.dir_z[l] = float(d.z());
      rh.ray.tnear[l] = 0.f;
      rh.ray.tfar[l] = float(t_max);
      rh.ray.mask[l] = 0xFFFFFFFFu;
      rh.ray.flags[l] = 0;
      rh.ray.time[l] = 0.f;
      rh.hit.geomID[l] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][l] = RTC_INVALID_GEOMETRY_ID;
    }
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    rtcIntersect8(valid, bvh_->scene, &ctx, &rh);
    for (std::size_t l = 0; l < lanes; ++l)
      t[first + l] = rh.hit.geomID[l] == RTC_INVALID_GEOMETRY_ID ? -1.0 : double(rh.ray.tfar[l]);
  }
}

namespace {

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5): the
// Voronoi region of p decides between a vertex, an edge and the face.
Eigen::Vector3f closestOnTriangle(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                  const Eigen::Vector3f& c) {
  const Eigen::Vector3f ab = b - a, ac = c - a, ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3f bp = p - b;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3f cp = p - c;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const float denom = 1.0f / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

struct ClosestQuery {
  const std::vector<const Mesh*>* meshes;
  Eigen::Vector3f p;
  float distance;
};

bool closestPrimitive(RTCPointQueryFunctionArguments* args) {
  auto* q = static_cast<ClosestQuery*>(args->userPtr);
  const Mesh& m = *(*q->meshes)[args->geomID];
  const Eigen::Vector3i& t = m.triangles[args->primID];
  const float d = (closestOnTriangle(q->p, m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]) - q->p).norm();
  if (!(d < q->distance)) return false;  // NaN too: a zero-area triangle divides by zero above
  q->distance = d;
  args->query->radius = d;  // Embree prunes the rest of the tree with the shrunk radius
  return true;
}

}  // namespace

double Scene::distanceToSurface(const Eigen::Vector3f& p, double max_m) const {
  if (!bvh_) build();
  ClosestQuery q{&bvh_->meshes, p, float(max_m)};
  RTCPointQuery query;
  query.x = p.x();
  query.y = p.y();
  query.z = p.z();
  query.radius = float(max_m);
  query.time = 0.f;
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(bvh_->scene, &query, &context, closestPrimitive, &q);
  return q.distance < float(max_m) ? double(q.distance) : std::numeric_limits<double>::infinity();
}

const std::vector<std::string>& builtinScenes() {
  static const std::vector<std::string> names = {"thesis_validation", "cage"};
  return names;
}

const std::vector<std::string>& cageObjects() {
  static const std::vector<std::string> names = {"cereal", "extinguisher", "head", "dinos", "router"};
  return names;
}

namespace {

Pose at(const Eigen::Vector3d& p, double yaw = 0.0) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = p;
  return T;
}

// Procedural stand-ins for the thesis' objects (Table 5.4), each inside its bounding cylinder
// (radius r, height h) with its base at z = 0 and its axis on z. Interpretations, documented in
// docs/scenes.md: the thesis gives only r, h and the centre.
Mesh proceduralObject(const std::string& name, double r, double h) {
  Mesh m;
  if (name == "cereal") {
    // A cereal box whose half-diagonal is r: 0.19 x 0.05 x h.
    const double w = 0.19, d = 0.05;
    m = transformed(makeBox({w, d, h}), at({0, 0, h / 2}));
  } else if (name == "extinguisher") {
    const double body_r = 0.075, body_h = 0.80 * h;
    m = transformed(makeCylinder(body_r, body_h, 32), at({0, 0, body_h / 2}));
    m.append(transformed(makeCone(body_r, 0.02, 0.10 * h, 32), at({0, 0, body_h})));
    m.append(transformed(makeCylinder(0.015, 0.10 * h, 12), at({0, 0, 0.95 * h})));
    // The hose nozzle sticks out sideways to the cylinder's radius.
    Pose nozzle = at({0.5 * (r + body_r) - 0.005, 0, 0.85 * h});
    nozzle.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
    m.append(transformed(makeCylinder(0.012, r - body_r + 0.01, 12), nozzle));
  } else if (name == "head") {
    // A bust: an ellipsoid 2r wide, 0.7 * 2r deep, h tall.
    m = transformed(makeSphere(0.5, 32), at({0, 0, h / 2}), Eigen::Vector3d(2 * r, 1.4 * r, h));
  } else if (name == "dinos") {
    m = transformed(makeBox({1.6 * r, 0.8 * r, 0.45 * h}), at({0, 0, 0.225 * h}));
    m.append(transformed(makeCylinder(0.25 * r, 0.4 * h, 16), at({0.45 * r, 0, 0.65 * h})));
    m.append(transformed(makeSphere(0.3 * r, 16), at({0.45 * r, 0, 0.85 * h + 0.0})));
  } else if (name == "router") {
    const double body_h = 0.18 * h;
    m = transformed(makeBox({1.5 * r, 0.9 * r, body_h}), at({0, 0, body_h / 2}));
    for (double x : {-0.6 * r, 0.0, 0.6 * r})
      m.append(transformed(makeCylinder(0.012, h - body_h, 12), at({x, -0.4 * r, body_h + (h - body_h) / 2})));
  } else {  // the validation cylinder
    m = transformed(makeCylinder(r, h, 48), at({0, 0, h / 2}));
  }
  return m;
}

// A mesh scaled uniformly to fit the bounding cylinder (r, h), base at z = 0, axis on z.
Mesh fitMesh(const Mesh& mesh, double r, double h, bool y_up) {
  Mesh m = mesh;
  if (y_up)
    for (auto& v : m.vertices) v = Eigen::Vector3f(v.x(), -v.z(), v.y());
  const Box3d b = m.bounds();
  const Eigen::Vector3d c = b.center();
  double mesh_r = 0;
  for (const auto& v : m.vertices) mesh_r = std::max(mesh_r, std::hypot(v.x() - c.x(), v.y() - c.y()));
  const double mesh_h = b.sizes().z();
  if (mesh_r <= 0 || mesh_h <= 0) throw IoError("mesh is degenerate (zero extent)");
  const double s = std::min(r / mesh_r, h / mesh_h);
  for (auto& v : m.vertices)
    v = Eigen::Vector3f(float((v.x() - c.x()) * s), float((v.y() - c.y()) * s), float((v.z() - b.min().z()) * s));
  return m;
}

void addFloor(Scene& s, double half) {
  s.add({"floor", transformed(makeBox({2 * half, 2 * half, 0.02}), at({0, 0, -0.01})), false});
}

void addSupport(Scene& s, const TargetObject& t, double footprint) {
  const double base = t.center_m.z() - t.height_m / 2;
  if (base < 0.01) return;
  s.add({"support", transformed(makeBox({footprint, footprint, base}), at({t.center_m.x(), t.center_m.y(), base / 2})),
         false});
}

struct CageObject {
  const char* name;
  double r, h;
  Eigen::Vector3d c;
};
const CageObject kCage[] = {{"cereal", 0.0975, 0.28, {0, 0, 0.85}},
                            {"extinguisher", 0.09, 0.5, {-1.0, -1.4, 0.25}},
                            {"head", 0.175, 0.16, {0, 0, 0.92}},
                            {"dinos", 0.08, 0.2, {1.1, -1.0, 0.83}},
                            {"router", 0.16, 0.235, {1.2, 0, 0.91}}};

}  // namespace

Scene makeBuiltinScene(const std::string& name, const std::string& object, const std::string& object_mesh,
                       bool object_mesh_y_up) {
  Scene s;
  s.name = name;
  std::string shape;
  if (name == "thesis_validation") {
    s.target = {{0, 0, 1.0}, 0.1, 0.2};
    shape = "cylinder";
    addFloor(s, 4.0);
    // A slim stand, narrower than the object, as in §5.2.1's figures.
    s.add({"stand", transformed(makeCylinder(0.05, 0.9, 24), at({0, 0, 0.45})), false});
    s.workspace = Box3d(Eigen::Vector3d(-3, -3, 0.1), Eigen::Vector3d(3, 3, 3));
  } else if (name == "cage") {
    const CageObject* found = nullptr;
    for (const auto& o : kCage)
      if (object == o.name) found = &o;
    if (!found) {
      std::string all;
      for (const auto& o : cageObjects()) all += (all.empty() ? "" : ", ") + o;
      throw ConfigError("cage scene: unknown object '" + object + "'; expected one of {" + all + "}");
    }
    s.target = {found->c, found->r, found->h};
    shape = object;
    s.name = "cage/" + object;
    addFloor(s, 2.0);
    // 3 x 3 x 3 m cage: walls as solid panels (a net is opaque to a depth camera at this range).
    const double half = 1.5, wall_t = 0.02;
    s.add({"wall_x+", transformed(makeBox({wall_t, 3.0, 3.0}), at({half + wall_t / 2, 0, 1.5})), false});
    s.add({"wall_x-", transformed(makeBox({wall_t, 3.0, 3.0}), at({-half - wall_t / 2, 0, 1.5})), false});
    s.add({"wall_y+", transformed(makeBox({3.0, wall_t, 3.0}), at({0, half + wall_t / 2, 1.5})), false});
    s.add({"wall_y-", transformed(makeBox({3.0, wall_t, 3.0}), at({0, -half - wall_t / 2, 1.5})), false});
    addSupport(s, s.target, std::max(0.3, 2 * found->r + 0.1));
    s.workspace = Box3d(Eigen::Vector3d(-half, -half, 0.1), Eigen::Vector3d(half, half, 2.9));
  } else {
    throw ConfigError("unknown scene '" + name + "'");
  }
  const TargetObject& t = s.target;
  Mesh local = object_mesh.empty() ? proceduralObject(shape, t.radius_m, t.height_m)
                                   : fitMesh(loadMesh(object_mesh), t.radius_m, t.height_m, object_mesh_y_up);
  s.add({"target", transformed(local, at({t.center_m.x(), t.center_m.y(), t.center_m.z() - t.height_m / 2})), true});
  return s;
}

void SceneFileConfig::declareParameters(ParamBinder<SceneFileConfig>& p) {
  p.add("workspace_min", &SceneFileConfig::workspace_min, "where the UAV may fly, min corner").withUnit("m");
  p.add("workspace_max", &SceneFileConfig::workspace_max, "where the UAV may fly, max corner").withUnit("m");
  p.add("floor", &SceneFileConfig::floor, "add a floor plane at z = 0");
  p.require(
      "workspace_min < workspace_max on every axis",
      [](const SceneFileConfig& c) { return (c.workspace_min.array() < c.workspace_max.array()).all(); },
      &SceneFileConfig::workspace_min, &SceneFileConfig::workspace_max);
}

void SceneObjectConfig::declareParameters(ParamBinder<SceneObjectConfig>& p) {
  p.add("name", &SceneObjectConfig::name, "object name");
  p.add("shape", &SceneObjectConfig::shape, "primitive or mesh").oneOf({"mesh", "box", "cylinder", "sphere"});
  p.add("mesh", &SceneObjectConfig::mesh, "mesh file (PLY/OBJ/OFF/STL), relative to the scene file");
  p.choice("up", &SceneObjectConfig::y_up, {{"z", false}, {"y", true}}, "the mesh file's up axis");
  p.add("size", &SceneObjectConfig::size, "box size, or (2r, 2r, h) of a cylinder/sphere; a mesh is fitted to it")
      .withUnit("m");
  p.add("scale", &SceneObjectConfig::scale,
        "a mesh: uniform scale factor from file units to metres instead of fitting it to size (0)")
      .range(0, 1e4);
  p.add("position", &SceneObjectConfig::position, "centre of the object's base (bottom face)").withUnit("m");
  p.add("yaw_deg", &SceneObjectConfig::yaw_deg, "rotation about z").withUnit("deg");
  p.add("target", &SceneObjectConfig::target, "the object to model (exactly one)");
  p.require(
      "size > 0 on every axis", [](const SceneObjectConfig& c) { return (c.size.array() > 0).all(); },
      &SceneObjectConfig::size);
}

Scene loadSceneFile(const std::string& path) {
  const YAML::Node root = loadYamlFile(path, "scene file");
  if (!root.IsMap())
    throw ConfigError(path + ": a scene file is a mapping (workspace_min, workspace_max, floor, objects)");
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  static const ParamSchema top = schemaOf<SceneFileConfig>();
  SceneFileConfig file_cfg;
  top.apply(&file_cfg, validateParams(top, root, path, "", {"objects"}, nullptr, "a scene file"));
  Scene s;
  s.name = std::filesystem::path(path).stem().string();
  s.workspace = Box3d(file_cfg.workspace_min, file_cfg.workspace_max);
  if (file_cfg.floor) addFloor(s, 0.5 * s.workspace.sizes().head<2>().maxCoeff() + 1.0);
  static const ParamSchema obj = schemaOf<SceneObjectConfig>();
  const YAML::Node objects = root["objects"];
  if (!objects || !objects.IsSequence() || objects.size() == 0)
    throw ConfigError(path + ": 'objects' must be a non-empty list of objects");
  int targets = 0;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const std::string key = "objects[" + std::to_string(i) + "]";
    SceneObjectConfig p;
    obj.apply(&p, validateParams(obj, objects[i], path, key, {}, nullptr, "a scene object"));
    const Eigen::Vector3d& size = p.size;
    const std::string& shape = p.shape;
    Mesh local;
    if (shape == "mesh") {
      std::string file = p.mesh;
      if (file.empty()) throw ConfigError(path + ": " + key + ".mesh: a mesh object needs a mesh file");
      if (std::filesystem::path(file).is_relative()) file = (dir / file).string();
      if (p.scale > 0) {
        // Keep the file's proportions and size, scaled; its base on `position`, centred in x and y.
        Mesh m = loadMesh(file);
        if (p.y_up)
          for (auto& v : m.vertices) v = Eigen::Vector3f(v.x(), -v.z(), v.y());
        const Box3d b = m.bounds();
        const Eigen::Vector3d offset(-b.center().x(), -b.center().y(), -b.min().z());
        local = transformed(transformed(m, Pose(Eigen::Translation3d(offset))), Pose::Identity(), p.scale);
      } else {
        local = fitMesh(loadMesh(file), 0.5 * std::max(size.x(), size.y()), size.z(), p.y_up);
      }
    } else if (shape == "box") {
      local = transformed(makeBox(size), at({0, 0, size.z() / 2}));
    } else if (shape == "cylinder") {
      local = transformed(makeCylinder(0.5, 1.0, 48), at({0, 0, size.z() / 2}), size);
    } else {
      local = transformed(makeSphere(0.5, 32), at({0, 0, size.z() / 2}), size);
    }
    const Pose T = at(p.position, p.yaw_deg * M_PI / 180.0);
    SceneObject so{p.name, transformed(local, T), p.target};
    // A scale or position that puts the object out of any room is a mistake, not a scene.
    const Box3d ob = so.mesh.bounds();
    if (!ob.min().allFinite() || !ob.max().allFinite() || ob.sizes().maxCoeff() > 1e3 ||
        ob.min().cwiseAbs().maxCoeff() > 1e4 || ob.max().cwiseAbs().maxCoeff() > 1e4)
      throw ConfigError(path + ": " + key + " ('" + p.name + "') would span [" + std::to_string(ob.min().x()) + ", " +
                        std::to_string(ob.max().x()) +
                        "] m in x: check its scale, size and position (objects up to "
                        "1 km, within 10 km of the origin)");
    if (so.is_target) {
      ++targets;
      const Box3d b = so.mesh.bounds();
      double r = 0;
      for (const auto& v : so.mesh.vertices)
        r = std::max(r, std::hypot(v.x() - b.center().x(), v.y() - b.center().y()));
      s.target = {b.center(), r, b.sizes().z()};
    }
    s.add(std::move(so));
  }
  if (targets != 1)
    throw ConfigError(path + ": exactly one object needs 'target: true' (found " + std::to_string(targets) + ")");
  return s;
}

}  // namespace vantage::sim
