#include "vantage/experiments/viewer.hpp"

#include <httplib.h>
#include <octomap/OcTree.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <boost/dll/runtime_symbol_info.hpp>
#include <condition_variable>
#include <cstring>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "vantage/capture_log.hpp"
#include "vantage/config.hpp"
#include "vantage/errors.hpp"
#include "vantage/io.hpp"
#include "vantage/mission.hpp"
#include "vantage/outputs.hpp"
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

// Every evaluated view, as views.csv has it: six floats a view (x y z yaw tilt, padding).
nlohmann::json viewsJson(const std::vector<ViewRow>& rows) {
  std::vector<float> pose, score;
  std::vector<std::int32_t> iteration, kind, seed;
  std::vector<std::string> kinds;
  for (const ViewRow& r : rows) {
    iteration.push_back(r.iteration);
    const View& v = r.v.view;
    pose.insert(pose.end(), {float(v.position_m.x()), float(v.position_m.y()), float(v.position_m.z()),
                             float(v.yaw_rad), float(v.tilt_rad), 0.f});
    score.push_back(float(r.v.score));
    const std::string k = toString(r.v.kind);
    auto it = std::find(kinds.begin(), kinds.end(), k);
    if (it == kinds.end()) it = kinds.insert(kinds.end(), k);
    kind.push_back(std::int32_t(it - kinds.begin()));
    seed.push_back(r.v.seed_index);
  }
  return {{"pose", base64(pose)}, {"score", base64(score)}, {"iteration", base64(iteration)},
          {"kind", base64(kind)}, {"kinds", kinds},         {"seed_index", base64(seed)},
          {"count", score.size()}};
}

// views.csv: iteration,x,y,z,yaw,tilt,score,kind,seed_index
std::vector<ViewRow> readViews(const fs::path& path) {
  std::vector<ViewRow> rows;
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
    ViewRow r{std::stoi(f[0]), {}};
    r.v.view = View{{std::stod(f[1]), std::stod(f[2]), std::stod(f[3])}, std::stod(f[4]), std::stod(f[5])};
    r.v.score = std::stod(f[6]);
    if (!parse(f[7], r.v.kind))
      throw IoError(path.string() + ":" + std::to_string(row) + ": unknown view kind '" + f[7] + "'");
    r.v.seed_index = std::stoi(f[8]);
    rows.push_back(r);
  }
  return rows;
}

// The estimated camera positions of every capture, in capture order.
nlohmann::json capturesJson(const std::vector<Capture>& captures) {
  std::vector<float> position;
  std::vector<std::int32_t> kind, iteration;
  for (const Capture& c : captures) {
    const Eigen::Vector3d t = c.T_world_camera_estimated.translation();
    position.insert(position.end(), {float(t.x()), float(t.y()), float(t.z())});
    kind.push_back(c.kind == CaptureKind::Main ? 0 : 1);
    iteration.push_back(c.iteration);
  }
  return {{"position", base64(position)}, {"kind", base64(kind)}, {"iteration", base64(iteration)}};
}

nlohmann::json modelJson(const std::vector<float>& xyz, std::size_t n, std::size_t max_points) {
  const std::size_t step = n > max_points ? (n + max_points - 1) / max_points : 1;
  std::vector<float> pts;
  for (std::size_t i = 0; i < n; i += step) pts.insert(pts.end(), xyz.begin() + 3 * i, xyz.begin() + 3 * i + 3);
  return {{"points", base64(pts)}, {"count", pts.size() / 3}, {"of", n}};
}

// model.ply as the modeller writes it: binary little-endian, float x y z per vertex.
nlohmann::json readModel(const fs::path& path, std::size_t max_points) {
  const std::string data = readFile(path);
  const std::size_t end = data.find("end_header\n");
  const std::size_t at = data.find("element vertex ");
  if (end == std::string::npos || at == std::string::npos ||
      data.find("format binary_little_endian") == std::string::npos)
    throw IoError("'" + path.string() + "' is not the modeller's binary PLY");
  const std::size_t n = std::stoul(data.substr(at + 15));
  const std::size_t body = end + 11;
  if (data.size() < body + 12 * n) throw IoError("'" + path.string() + "' is shorter than its header says");
  std::vector<float> xyz(3 * n);
  std::memcpy(xyz.data(), data.data() + body, 12 * n);
  return modelJson(xyz, n, max_points);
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

// The page around `data`: the template with three.js inlined.
std::string pageOf(const nlohmann::json& data) {
  const fs::path html = sharedFile("viewer/view.html"), three = sharedFile("viewer/three.module.min.js"),
                 orbit = sharedFile("viewer/OrbitControls.js");
  if (html.empty() || three.empty() || orbit.empty())
    throw IoError(
        "the viewer's files (share/vantage/viewer/: view.html, three.js) are missing next to vantage; "
        "rebuild with scripts/setup, which fetches three.js");
  std::string page = readFile(html);
  replaceOnce(page, "VANTAGE_THREE_URL", dataUrl(three));
  replaceOnce(page, "VANTAGE_ORBIT_URL", dataUrl(orbit));
  embedJson(page, "VANTAGE_DATA", data);
  return page;
}

// The scene's ground truth, the target box and the workspace, as a mission of `config` builds them.
nlohmann::json worldJson(const WorldGeometry& world) {
  nlohmann::json data;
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
  return data;
}

}  // namespace

MapHistory::MapHistory(const Box3d& target, double resolution) : target_(target), resolution_(resolution) {
  near_ = target;
  near_.extend(target.min() - Eigen::Vector3d::Constant(0.3));
  near_.extend(target.max() + Eigen::Vector3d::Constant(0.3));
}

void MapHistory::add(const WorldModel& map) {
  const octomap::OcTree& tree = map.octree();
  const int s = snapshots_++;
  if (s == 0) {
    for (const Eigen::Vector3d& c : map.cellCentres(target_))
      if (!tree.search(c.x(), c.y(), c.z())) unknown_.push_back(c.cast<float>());
    known_at_.assign(unknown_.size(), kNever);
  } else {
    for (std::size_t i = 0; i < unknown_.size(); ++i)
      if (known_at_[i] == kNever && tree.search(double(unknown_[i].x()), unknown_[i].y(), unknown_[i].z()))
        known_at_[i] = s;
  }
  // Occupied leaves near the target. A pruned node stands for k^3 leaves: one per leaf inside the
  // near box, found by index range, so a large solid prior costs only what is drawn.
  const double r = resolution_;
  std::vector<char> seen(centres_.size(), 0);
  auto visit = [&](const Eigen::Vector3d& p) {
    const octomap::OcTreeKey key = tree.coordToKey(p.x(), p.y(), p.z());
    const std::uint64_t k = std::uint64_t(key[0]) | std::uint64_t(key[1]) << 16 | std::uint64_t(key[2]) << 32;
    auto [it, inserted] = index_.try_emplace(k, centres_.size());
    if (inserted) {
      centres_.push_back(p.cast<float>());
      toggles_.emplace_back();
      occupied_.push_back(0);
      seen.push_back(0);
    }
    const std::size_t v = it->second;
    seen[v] = 1;
    if (!occupied_[v]) {
      toggles_[v].push_back(s);
      occupied_[v] = 1;
    }
  };
  for (auto it = tree.begin_leafs(), e = tree.end_leafs(); it != e; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double half = it.getSize() / 2;
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    const Eigen::Vector3d lo = c - Eigen::Vector3d::Constant(half), hi = c + Eigen::Vector3d::Constant(half);
    if ((hi.array() < near_.min().array()).any() || (lo.array() > near_.max().array()).any()) continue;
    const int k = int(std::lround(2 * half / r));
    int from[3], to[3];
    for (int a = 0; a < 3; ++a) {
      from[a] = std::max(0, int(std::floor((near_.min()[a] - lo[a]) / r)));
      to[a] = std::min(k, int(std::ceil((near_.max()[a] - lo[a]) / r)));
    }
    for (int a = from[0]; a < to[0]; ++a)
      for (int b = from[1]; b < to[1]; ++b)
        for (int d = from[2]; d < to[2]; ++d)
          visit(lo + (Eigen::Vector3d(a, b, d) + Eigen::Vector3d::Constant(0.5)) * r);
  }
  for (std::size_t v = 0; v < centres_.size(); ++v)
    if (occupied_[v] && !seen[v]) {
      toggles_[v].push_back(s);
      occupied_[v] = 0;
    }
}

nlohmann::json MapHistory::json() const {
  std::vector<float> occupied, unknown;
  std::vector<std::int32_t> start{0}, toggles;
  for (std::size_t v = 0; v < centres_.size(); ++v) {
    occupied.insert(occupied.end(), {centres_[v].x(), centres_[v].y(), centres_[v].z()});
    toggles.insert(toggles.end(), toggles_[v].begin(), toggles_[v].end());
    start.push_back(std::int32_t(toggles.size()));
  }
  for (const auto& c : unknown_) unknown.insert(unknown.end(), {c.x(), c.y(), c.z()});
  std::vector<std::int32_t> known_at(known_at_.begin(), known_at_.end());
  return {{"resolution", resolution_},           {"snapshots", snapshots_},
          {"occupied", base64(occupied)},        {"occupied_start", base64(start)},
          {"occupied_toggles", base64(toggles)}, {"unknown", base64(unknown)},
          {"unknown_known_at", base64(known_at)}};
}

nlohmann::json viewData(const std::string& run_dir, const PluginRegistry& registry, const ViewOptions& options) {
  const fs::path dir(run_dir);
  for (const char* f : {"summary.json", "config.resolved.yaml"})
    if (!fs::is_regular_file(dir / f))
      throw IoError("'" + run_dir + "' is not a run folder: it has no " + f + " (vantage run --out writes one)");
  const nlohmann::json summary = nlohmann::json::parse(readFile(dir / "summary.json"));
  const MissionConfig cfg = loadConfig((dir / "config.resolved.yaml").string(), registry);
  const WorldGeometry world = worldGeometry(cfg);
  nlohmann::json data = worldJson(world);
  data["summary"] = summary;
  data["views"] =
      viewsJson(fs::is_regular_file(dir / "views.csv") ? readViews(dir / "views.csv") : std::vector<ViewRow>{});
  if (fs::is_regular_file(dir / "model.ply")) data["model"] = readModel(dir / "model.ply", options.max_model_points);

  // The map before every step and after the last: replayed from the saved clouds as the mission
  // updated it (the main clouds at their estimated poses, from the start map); with no clouds,
  // the final map alone.
  MapHistory history(world.target_box, cfg.map.resolution_m);
  if (fs::is_regular_file(dir / "clouds/poses.csv")) {
    std::vector<Capture> captures;
    for (RecordedCapture& r : readCaptureLog(dir.string())) captures.push_back(std::move(r.capture));
    data["captures"] = capturesJson(captures);
    std::unique_ptr<WorldModel> map = startMap(cfg);
    history.add(*map);
    const int threads = cfg.threads > 0 ? cfg.threads : int(std::max(1u, std::thread::hardware_concurrency()));
    std::size_t c = 0;
    for (const auto& it : summary.at("iterations")) {
      const int k = it.at("iteration").get<int>();
      for (; c < captures.size() && captures[c].iteration <= k; ++c)
        if (captures[c].kind == CaptureKind::Main)
          map->insertCloud(toWorld(captures[c].points_camera, captures[c].T_world_camera_estimated),
                           captures[c].T_world_camera_estimated.translation(), threads);
      history.add(*map);
    }
    data["map"] = history.json();
    data["map"]["final_only"] = false;
  } else if (fs::is_regular_file(dir / "map_final.bt")) {
    history.add(WorldModel::loadBinary((dir / "map_final.bt").string()));
    data["map"] = history.json();
    data["map"]["final_only"] = true;
  }
  return data;
}

std::string writeView(const std::string& run_dir, const PluginRegistry& registry, const ViewOptions& options) {
  const std::string page = pageOf(viewData(run_dir, registry, options));
  std::string out = options.out_file.empty() ? (fs::path(run_dir) / "view.html").string() : options.out_file;
  writeFileAtomically(out, [&](std::ostream& o) { o << page; });
  return out;
}

// --- live ---------------------------------------------------------------------------------------

LiveRunData::LiveRunData(const MissionConfig& config, const ViewOptions& options) : options_(options) {
  const WorldGeometry g = worldGeometry(config);
  world_ = worldJson(g);
  history_ = std::make_unique<MapHistory>(g.target_box, config.map.resolution_m);
}

LiveRunData::~LiveRunData() = default;

nlohmann::json LiveRunData::update(const MissionProgress& p) {
  // One snapshot per step (and the start map); the final call adds the model, not a map.
  if (!p.done) history_->add(p.map);
  nlohmann::json data = world_;
  data["summary"] = summaryJson(p.summary);
  if (!p.done) data["summary"]["status"] = "running";
  data["views"] = viewsJson(p.views);
  data["captures"] = capturesJson(p.captures);
  data["map"] = history_->json();
  data["map"]["final_only"] = false;
  if (p.model) {
    std::vector<float> xyz;
    xyz.reserve(3 * p.model->size());
    for (const auto& q : *p.model) xyz.insert(xyz.end(), {q.x(), q.y(), q.z()});
    data["model"] = modelJson(xyz, p.model->size(), options_.max_model_points);
  }
  return data;
}

struct PageServer::Impl {
  httplib::Server server;
  std::thread thread;
  std::string url;
  std::mutex mutex;
  std::condition_variable changed;
  nlohmann::json data;
  std::string page;  // the page with the data of `version` embedded
  std::uint64_t version = 0;
  bool stopping = false;
  std::atomic<int> pages_served{0};
};

PageServer::PageServer(const ServeOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.server.Get("/", [this](const httplib::Request& req, httplib::Response& res) {
    std::string page;
    {
      std::lock_guard<std::mutex> lock(impl_->mutex);
      page = impl_->page;
    }
    if (page.empty()) {
      res.status = 503;
      res.set_content("no data yet", "text/plain");
      return;
    }
    res.set_header("Cache-Control", "no-store");
    res.set_content(page, "text/html; charset=utf-8");
    const int n = ++impl_->pages_served;
    spdlog::info("[view] page sent to {} ({} so far)", req.remote_addr, n);
  });
  // Long poll: answers when the data is newer than `after`, or after 20 s with 204.
  m.server.Get("/data", [this](const httplib::Request& req, httplib::Response& res) {
    std::uint64_t after = 0;
    if (req.has_param("after")) after = std::strtoull(req.get_param_value("after").c_str(), nullptr, 10);
    std::unique_lock<std::mutex> lock(impl_->mutex);
    impl_->changed.wait_for(lock, std::chrono::seconds(20), [&] { return impl_->version > after || impl_->stopping; });
    if (impl_->version <= after) {
      res.status = 204;
      return;
    }
    res.set_header("Cache-Control", "no-store");
    res.set_content(impl_->data.dump(), "application/json");
  });
  // httplib's default adds SO_REUSEPORT, which lets a second server share a busy port.
  m.server.set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  int port = options.port;
  if (port == 0) {
    port = m.server.bind_to_any_port(options.bind);
    if (port < 0) throw IoError("cannot listen on " + options.bind + " (no free port)");
  } else if (!m.server.bind_to_port(options.bind, port)) {
    throw IoError("cannot listen on " + options.bind + ":" + std::to_string(port) +
                  " (in use, or not this machine's address?): pass --port 0 for any free port");
  }
  m.url = "http://" + (options.bind == "0.0.0.0" ? std::string("127.0.0.1") : options.bind) + ":" +
          std::to_string(port) + "/";
  m.thread = std::thread([this] { impl_->server.listen_after_bind(); });
}

PageServer::~PageServer() {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->stopping = true;
  }
  impl_->changed.notify_all();
  impl_->server.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

const std::string& PageServer::url() const { return impl_->url; }

void PageServer::publish(nlohmann::json data, bool done) {
  std::string page;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    data["live"] = {{"version", impl_->version + 1}, {"done", done}};
  }
  page = pageOf(data);  // outside the lock: a few MB of base64
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->data = std::move(data);
    impl_->page = std::move(page);
    ++impl_->version;
  }
  impl_->changed.notify_all();
}

}  // namespace vantage::experiments
