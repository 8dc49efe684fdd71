#include "vantage/capture_log.hpp"

#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "vantage/errors.hpp"
#include "vantage/io.hpp"

namespace vantage {

namespace {
const char* kHeader =
    "file,kind,iteration,stamp_s,est_x,est_y,est_z,est_qw,est_qx,est_qy,est_qz,true_x,true_y,true_z,true_qw,true_qx,"
    "true_qy,true_qz,cmd_x,cmd_y,cmd_z,cmd_yaw_rad,cmd_tilt_rad";
constexpr int kColumns = 23;

void writePose(std::ostream& o, const Pose& T) {
  const Eigen::Quaterniond q(T.linear());
  const Eigen::Vector3d t = T.translation();
  o << ',' << t.x() << ',' << t.y() << ',' << t.z() << ',' << q.w() << ',' << q.x() << ',' << q.y() << ',' << q.z();
}

Pose poseFrom(const std::vector<std::string>& f, int at) {
  const Eigen::Vector3d t(std::stod(f[at]), std::stod(f[at + 1]), std::stod(f[at + 2]));
  Eigen::Quaterniond q(std::stod(f[at + 3]), std::stod(f[at + 4]), std::stod(f[at + 5]), std::stod(f[at + 6]));
  if (!(q.norm() > 0.5 && q.norm() < 1.5)) throw std::invalid_argument("not a unit quaternion");
  q.normalize();
  Pose T = Pose::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = t;
  return T;
}
}  // namespace

void writeCaptureLog(const std::string& dir, const std::vector<Capture>& captures,
                     const std::vector<std::optional<Pose>>& truth) {
  ensureDirectory(dir + "/clouds");
  std::vector<std::string> names;
  for (std::size_t i = 0; i < captures.size(); ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "%03zu_%s.pcd", i, toString(captures[i].kind));
    names.push_back(name);
    writePcd(dir + "/clouds/" + name, captures[i].points_camera, captures[i].T_world_camera_estimated);
  }
  writeFileAtomically(dir + "/clouds/poses.csv", [&](std::ostream& o) {
    o << kHeader << '\n' << std::setprecision(17);
    for (std::size_t i = 0; i < captures.size(); ++i) {
      const Capture& c = captures[i];
      o << names[i] << ',' << toString(c.kind) << ',' << c.iteration << ',' << c.stamp_s;
      writePose(o, c.T_world_camera_estimated);
      if (i < truth.size() && truth[i])
        writePose(o, *truth[i]);
      else
        o << ",,,,,,,";
      o << ',' << c.view_commanded.position_m.x() << ',' << c.view_commanded.position_m.y() << ','
        << c.view_commanded.position_m.z() << ',' << c.view_commanded.yaw_rad << ',' << c.view_commanded.tilt_rad
        << '\n';
    }
  });
}

std::vector<RecordedCapture> readCaptureLog(const std::string& run_dir) {
  const std::string path = run_dir + "/clouds/poses.csv";
  std::ifstream in(path);
  if (!in) throw IoError(path + ": cannot open the capture log (is '" + run_dir + "' a run folder with clouds?)");
  std::string line;
  std::getline(in, line);
  if (line != kHeader)
    throw IoError(path + ":1: not a Vantage capture log of this version (expected the header '" + std::string(kHeader) +
                  "')");
  std::vector<RecordedCapture> out;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    if (!line.empty() && line.back() == ',') f.emplace_back();
    const std::string where = path + ":" + std::to_string(n);
    if (int(f.size()) != kColumns)
      throw IoError(where + ": expected " + std::to_string(kColumns) + " columns, found " + std::to_string(f.size()));
    RecordedCapture r;
    try {
      r.file = f[0];
      if (f[1] != "main" && f[1] != "help") throw std::invalid_argument("kind '" + f[1] + "' is neither main nor help");
      r.capture.kind = f[1] == "main" ? CaptureKind::Main : CaptureKind::Help;
      r.capture.iteration = std::stoi(f[2]);
      r.capture.stamp_s = std::stod(f[3]);
      r.capture.T_world_camera_estimated = poseFrom(f, 4);
      if (!f[11].empty()) r.T_world_camera_true = poseFrom(f, 11);
      r.capture.view_commanded = View(Eigen::Vector3d(std::stod(f[18]), std::stod(f[19]), std::stod(f[20])),
                                      std::stod(f[21]), std::stod(f[22]));
    } catch (const std::exception& e) {
      throw IoError(where + ": " + e.what());
    }
    if (r.file.find('/') != std::string::npos || r.file.find("..") != std::string::npos)
      throw IoError(where + ": the cloud file '" + r.file + "' must lie in clouds/");
    r.capture.points_camera = readPcd(run_dir + "/clouds/" + r.file);
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace vantage
