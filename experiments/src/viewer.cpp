#include "vantage/experiments/viewer.hpp"

#include <octomap/OcTree.h>

#include <boost/dll/runtime_symbol_info.hpp>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "vantage/capture_log.hpp"
#include "vantage/config.hpp"
#include "vantage/errors.hpp"
#include "vantage/io.hpp"
#include "vantage/mission.hpp"
#include "vantage/sim/scene.hpp"
#include "vantage/world_model.hpp"

namespace fs = std::filesystem;

namespace vantage::experiments {

fs::path sharedFile(const std::string& relative) {
  const fs::path exe = boost::dll::program_location().string();
  // Beside this library too: a host that is not ours (python3 importing the vantage module).
  const fs::path lib = fs::weakly_canonical(boost::dll::this_line_location().string());  // not via an RPATH's ".."
  for (const fs::path& c : {exe.parent_path().parent_path() / "share/vantage" / relative, exe.parent_path() / relative,
                            lib.parent_path().parent_path() / "share/vantage" / relative})
    if (fs::exists(c)) return c;
  return {};
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("cannot read '" + path.string() + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void embedJson(std::string& page, const std::string& key, const nlohmann::json& data) {
  // `</` inside a script element would end it early; JSON allows the escaped form.
  std::string json = data.dump();
  for (std::size_t at = 0; (at = json.find("</", at)) != std::string::npos; at += 3) json.replace(at, 2, "<\\/");
  const std::size_t at = page.find(key);
  if (at == std::string::npos) throw Error("page template: no " + key);
  page.replace(at, key.size(), json);
}

namespace {

std::string base64(const void* data, std::size_t size) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* b = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve(4 * ((size + 2) / 3));
  for (std::size_t i = 0; i < size; i += 3) {
    const unsigned v =
        unsigned(b[i]) << 16 | (i + 1 < size ? unsigned(b[i + 1]) << 8 : 0u) | (i + 2 < size ? unsigned(b[i + 2]) : 0u);
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < size ? k[(v >> 6) & 63] : '=';
    out += i + 2 < size ? k[v & 63] : '=';
  }
  return out;
}
template <class T>
std::string base64(const std::vector<T>& v) {
  return base64(v.data(), v.size() * sizeof(T));
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
  return f;
}

// views.csv: iteration,x,y,z,yaw,tilt,score,kind,seed_index
nlohmann::json readViews(const fs::path& path) {
  std::vector<float> pose, score;
  std::vector<std::int32_t> iteration, kind, seed;
  std::vector<std::string> kinds;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    const auto f = splitCsv(line);
    if (f.size() != 9)
      throw IoError(path.string() + ":" + std::to_string(row) + ": expected 9 columns, found " +
                    std::to_string(f.size()));
    iteration.push_back(std::stoi(f[0]));
    for (int k = 1; k <= 5; ++k) pose.push_back(std::stof(f[std::size_t(k)]));
    pose.push_back(0.f);  // six floats a view: x y z yaw tilt, padding
    score.push_back(std::stof(f[6]));
    auto it = std::find(kinds.begin(), kinds.end(), f[7]);
    if (it == kinds.end()) it = kinds.insert(kinds.end(), f[7]);
    kind.push_back(std::int32_t(it - kinds.begin()));
    seed.push_back(std::stoi(f[8]));
  }
  return {{"pose", base64(pose)}, {"score", base64(score)}, {"iteration", base64(iteration)},
          {"kind", base64(kind)}, {"kinds", kinds},         {"seed_index", base64(seed)},
          {"count", score.size()}};
}

// The estimated camera positions of every capture, in capture order (the replay executor's reader).
nlohmann::json readCaptures(const fs::path& run_dir) {
  std::vector<float> position;
  std::vector<std::int32_t> kind, iteration;
  for (const RecordedCapture& r : readCaptureLog(run_dir.string())) {
    const Eigen::Vector3d t = r.capture.T_world_camera_estimated.translation();
    position.insert(position.end(), {float(t.x()), float(t.y()), float(t.z())});
    kind.push_back(r.capture.kind == CaptureKind::Main ? 0 : 1);
    iteration.push_back(r.capture.iteration);
  }
  return {{"position", base64(position)}, {"kind", base64(kind)}, {"iteration", base64(iteration)}};
}

// model.ply as the modeller writes it: binary little-endian, float x y z per vertex.
nlohmann::json readModel(const fs::path& path, std::size_t max_points) {
  const std::string data = readFile(path);
  const std::size_t end = data.find("end_header\n");
  std::size_t n = 0;
  const std::size_t at = data.find("element vertex ");
  if (end == std::string::npos || at == std::string::npos ||
      data.find("format binary_little_endian") == std::string::npos)
    throw IoError("'" + path.string() + "' is not the modeller's binary PLY");
  n = std::stoul(data.substr(at + 15));
  const std::size_t body = end + 11;
  if (data.size() < body + 12 * n) throw IoError("'" + path.string() + "' is shorter than its header says");
  const std::size_t step = n > max_points ? (n + max_points - 1) / max_points : 1;
  std::vector<float> pts;
  for (std::size_t i = 0; i < n; i += step) {
    float p[3];
    std::memcpy(p, data.data() + body + 12 * i, sizeof p);
    pts.insert(pts.end(), p, p + 3);
  }
  return {{"points", base64(pts)}, {"count", pts.size() / 3}, {"of", n}};
}

// The final map near the target: occupied leaves, and the target box's never-observed cells.
nlohmann::json readMap(const fs::path& path, const Box3d& target) {
  const WorldModel map = WorldModel::loadBinary(path.string());
  const octomap::OcTree& tree = map.octree();
  const double r = map.resolution();
  Box3d near = target;
  near.extend(target.min() - Eigen::Vector3d::Constant(0.3));
  near.extend(target.max() + Eigen::Vector3d::Constant(0.3));
  std::vector<float> occupied, unknown;
  for (auto it = tree.begin_leafs(), e = tree.end_leafs(); it != e; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    // A pruned node stands for k^3 leaves: one cube per leaf inside the near box, found by index
    // range, so a large solid prior costs only what is drawn.
    const double half = it.getSize() / 2;
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    const Eigen::Vector3d lo = c - Eigen::Vector3d::Constant(half), hi = c + Eigen::Vector3d::Constant(half);
    if ((hi.array() < near.min().array()).any() || (lo.array() > near.max().array()).any()) continue;
    const int k = int(std::lround(2 * half / r));
    int from[3], to[3];
    for (int a = 0; a < 3; ++a) {
      from[a] = std::max(0, int(std::floor((near.min()[a] - lo[a]) / r)));
      to[a] = std::min(k, int(std::ceil((near.max()[a] - lo[a]) / r)));
    }
    for (int a = from[0]; a < to[0]; ++a)
      for (int b = from[1]; b < to[1]; ++b)
        for (int d = from[2]; d < to[2]; ++d) {
          const Eigen::Vector3d p = lo + (Eigen::Vector3d(a, b, d) + Eigen::Vector3d::Constant(0.5)) * r;
          occupied.insert(occupied.end(), {float(p.x()), float(p.y()), float(p.z())});
        }
  }
  for (double x = target.min().x() + r / 2; x < target.max().x(); x += r)
    for (double y = target.min().y() + r / 2; y < target.max().y(); y += r)
      for (double z = target.min().z() + r / 2; z < target.max().z(); z += r)
        if (!tree.search(x, y, z)) unknown.insert(unknown.end(), {float(x), float(y), float(z)});
  return {{"resolution", r}, {"occupied", base64(occupied)}, {"unknown", base64(unknown)}};
}

nlohmann::json box(const Box3d& b) {
  return {{"min", {b.min().x(), b.min().y(), b.min().z()}}, {"max", {b.max().x(), b.max().y(), b.max().z()}}};
}

std::string dataUrl(const fs::path& path) {
  return "data:text/javascript;base64," + base64(readFile(path).data(), fs::file_size(path));
}

void replaceOnce(std::string& text, const std::string& key, const std::string& value) {
  const std::size_t at = text.find(key);
  if (at == std::string::npos) throw Error("viewer template: no " + key);
  text.replace(at, key.size(), value);
}

}  // namespace

std::string writeView(const std::string& run_dir, const PluginRegistry& registry, const ViewOptions& options) {
  const fs::path dir(run_dir);
  for (const char* f : {"summary.json", "config.resolved.yaml"})
    if (!fs::is_regular_file(dir / f))
      throw IoError("'" + run_dir + "' is not a run folder: it has no " + f + " (vantage run --out writes one)");
  const fs::path html = sharedFile("viewer/view.html"), three = sharedFile("viewer/three.module.min.js"),
                 orbit = sharedFile("viewer/OrbitControls.js");
  if (html.empty() || three.empty() || orbit.empty())
    throw IoError(
        "the viewer's files (share/vantage/viewer/: view.html, three.js) are missing next to vantage; "
        "rebuild with scripts/setup, which fetches three.js");

  nlohmann::json data;
  data["summary"] = nlohmann::json::parse(readFile(dir / "summary.json"));
  const MissionConfig cfg = loadConfig((dir / "config.resolved.yaml").string(), registry);
  const WorldGeometry world = worldGeometry(cfg);
  data["target"] = box(world.target_box);
  data["workspace"] = box(world.workspace);
  data["scene"] = nlohmann::json::array();
  if (world.scene)
    for (const auto& o : world.scene->objects()) {
      std::vector<float> v;
      std::vector<std::int32_t> t;
      for (const auto& p : o.mesh.vertices) v.insert(v.end(), {p.x(), p.y(), p.z()});
      for (const auto& tri : o.mesh.triangles) t.insert(t.end(), {tri[0], tri[1], tri[2]});
      data["scene"].push_back(
          {{"name", o.name}, {"target", o.is_target}, {"vertices", base64(v)}, {"triangles", base64(t)}});
    }
  data["views"] =
      fs::is_regular_file(dir / "views.csv")
          ? readViews(dir / "views.csv")
          : nlohmann::json{
                {"pose", ""},       {"score", ""}, {"iteration", ""}, {"kind", ""}, {"kinds", nlohmann::json::array()},
                {"seed_index", ""}, {"count", 0}};
  if (fs::is_regular_file(dir / "clouds/poses.csv")) data["captures"] = readCaptures(dir);
  if (fs::is_regular_file(dir / "model.ply")) data["model"] = readModel(dir / "model.ply", options.max_model_points);
  if (fs::is_regular_file(dir / "map_final.bt")) data["map"] = readMap(dir / "map_final.bt", world.target_box);

  std::string page = readFile(html);
  replaceOnce(page, "VANTAGE_THREE_URL", dataUrl(three));
  replaceOnce(page, "VANTAGE_ORBIT_URL", dataUrl(orbit));
  embedJson(page, "VANTAGE_DATA", data);
  std::string out = options.out_file.empty() ? (dir / "view.html").string() : options.out_file;
  writeFileAtomically(out, [&](std::ostream& o) { o << page; });
  return out;
}

}  // namespace vantage::experiments
