// The ros executor end to end against a real ROS master: each test starts its own rosmaster on a
// free port and `vantage ros-sim` (the simulated UAV and depth camera on MAVROS' topics), then
// flies `vantage run configs/ros_sim.yaml` (or the executor in this process) through them.
// Every wait is on a condition with a deadline.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "test_support.hpp"
#include "vantage/capture_log.hpp"
#include "vantage/roles/executor.hpp"

namespace fs = std::filesystem;
using namespace vantage;
using Clock = std::chrono::steady_clock;

namespace {

double wallNow() { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); }

int freePort() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  if (::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    ::close(s);
    return 11311;  // the default port: the test then fails saying the master did not start
  }
  const int port = ntohs(a.sin_port);
  ::close(s);
  return port;
}

bool portOpen(int port) {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(std::uint16_t(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool ok = ::connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(s);
  return ok;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

template <class Pred>
bool waitUntil(Pred pred, double timeout_s) {
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (Clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pred();
}

// A child process in a process group of its own, output to a log file, killed with its group
// when the test ends.
class Process {
 public:
  Process(const std::vector<std::string>& argv, const std::string& log) : log_(log) {
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      std::FILE* f = std::fopen(log.c_str(), "w");
      if (f) {
        ::dup2(fileno(f), 1);
        ::dup2(fileno(f), 2);
      }
      std::vector<char*> av;
      for (const auto& a : argv) av.push_back(const_cast<char*>(a.c_str()));
      av.push_back(nullptr);
      ::execvp(av[0], av.data());
      std::_Exit(127);
    }
    ::setpgid(pid_, pid_);
  }
  ~Process() {
    if (!exited_) {
      ::kill(-pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  void signal(int sig) const { ::kill(pid_, sig); }
  /// The exit code (128 + signal when killed), or nullopt when still running after timeout_s.
  std::optional<int> wait(double timeout_s) {
    if (exited_) return code_;
    const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (true) {
      int st = 0;
      if (::waitpid(pid_, &st, WNOHANG) == pid_) {
        exited_ = true;
        code_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        return code_;
      }
      if (Clock::now() > end) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  std::string output() const { return slurp(log_); }

 private:
  pid_t pid_ = -1;
  std::string log_;
  bool exited_ = false;
  int code_ = -1;
};

struct Setpoint {
  double t, x, y, z, yaw;
};
std::vector<Setpoint> readSetpoints(const std::string& path) {
  std::vector<Setpoint> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    Setpoint s{};
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf", &s.t, &s.x, &s.y, &s.z, &s.yaw) == 5) out.push_back(s);
  }
  return out;
}
struct CloudRow {
  double stamp;
  Eigen::Vector3d est;
};
std::vector<CloudRow> readCloudLog(const std::string& path) {
  std::vector<CloudRow> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    CloudRow r{};
    double yaw = 0;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf", &r.stamp, &r.est.x(), &r.est.y(), &r.est.z(), &yaw) == 5)
      out.push_back(r);
  }
  return out;
}

// A ROS master and the simulated UAV, both on a free port of this test's own.
class RosWorld {
 public:
  explicit RosWorld(const std::string& name, const std::vector<std::string>& sim_args = {})
      : dir_(test::tempDir(name)) {
    ::setenv("ROS_IP", "127.0.0.1", 1);
    ::setenv("ROS_HOME", dir_.c_str(), 1);
    ::setenv("ROS_LOG_DIR", (dir_ + "/roslog").c_str(), 1);
    // A free port can be taken before rosmaster binds it (by another test's master, say): then
    // ours exits, and another port is tried.
    for (int attempt = 0; attempt < 5 && !master_; ++attempt) {
      port_ = freePort();
      master_ = std::make_unique<Process>(std::vector<std::string>{"rosmaster", "--core", "-p", std::to_string(port_)},
                                          dir_ + "/master.log");
      const bool up = waitUntil([&] { return portOpen(port_) || master_->wait(0).has_value(); }, 30);
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      if (!up || master_->wait(0).has_value()) master_.reset();
    }
    EXPECT_TRUE(master_) << "rosmaster did not start: " << slurp(dir_ + "/master.log");
    uri_ = "http://127.0.0.1:" + std::to_string(port_);
    ::setenv("ROS_MASTER_URI", uri_.c_str(), 1);
    std::vector<std::string> argv{std::string(VANTAGE_CLI),
                                  "ros-sim",
                                  test::sourcePath("configs/ros_sim.yaml"),
                                  "--setpoint-log",
                                  setpoints(),
                                  "--cloud-log",
                                  clouds()};
    argv.insert(argv.end(), sim_args.begin(), sim_args.end());
    sim_ = std::make_unique<Process>(argv, dir_ + "/ros_sim.log");
    EXPECT_TRUE(waitUntil([&] { return sim_->output().find("ros-sim:") != std::string::npos; }, 60)) << sim_->output();
  }
  ~RosWorld() {
    sim_.reset();
    master_.reset();
  }
  const std::string& dir() const { return dir_; }
  const std::string& uri() const { return uri_; }
  std::string setpoints() const { return dir_ + "/setpoints.csv"; }
  std::string clouds() const { return dir_ + "/clouds.csv"; }
  std::string simOutput() const { return sim_ ? sim_->output() : ""; }

  /// `vantage run configs/ros_sim.yaml --out DIR/<run> --set ...`, started.
  std::unique_ptr<Process> startMission(const std::string& run, const std::vector<std::string>& sets = {}) const {
    std::vector<std::string> argv{
        std::string(VANTAGE_CLI), "--log-level", "warn", "run", test::sourcePath("configs/ros_sim.yaml"), "--out",
        dir_ + "/" + run};
    for (const auto& s : sets) argv.insert(argv.end(), {"--set", s});
    return std::make_unique<Process>(argv, dir_ + "/" + run + ".log");
  }

 private:
  std::string dir_;
  int port_ = 0;
  std::string uri_;
  std::unique_ptr<Process> master_, sim_;
};

nlohmann::json summaryOf(const std::string& run_dir) {
  std::ifstream in(run_dir + "/summary.json");
  return nlohmann::json::parse(in);
}

// The executor's hold: the setpoint it streamed last, until the mission ended, is the position
// its reason names ("...; holding at (x, y, z)"). Returns it.
Eigen::Vector3d expectHoldAtTheEnd(const std::vector<Setpoint>& sp, const std::string& reason) {
  Eigen::Vector3d said(NAN, NAN, NAN);
  const std::size_t at = reason.find("holding at (");
  EXPECT_NE(at, std::string::npos) << reason;
  if (at == std::string::npos || sp.empty()) return said;
  EXPECT_EQ(std::sscanf(reason.c_str() + at, "holding at (%lf, %lf, %lf)", &said.x(), &said.y(), &said.z()), 3);
  Eigen::Vector3d last(sp.back().x, sp.back().y, sp.back().z);
  EXPECT_LT((last - said).norm(), 0.001) << "last setpoint " << last.transpose() << ", reason: " << reason;
  return last;
}

}  // namespace

TEST(RosExecutor, FliesTheThesisMethodThroughRosTopicsLikeTheSimulator) {
  RosWorld ros("ros_mission");
  const double t0 = wallNow();
  auto mission = ros.startMission("run", {"executor.bag=" + ros.dir() + "/flight.bag"});
  const auto rc = mission->wait(400);
  const double t1 = wallNow();
  ASSERT_TRUE(rc.has_value()) << "the mission did not end in 400 s\n" << mission->output();
  ASSERT_EQ(*rc, 0) << mission->output() << ros.simOutput();
  const auto s = summaryOf(ros.dir() + "/run");
  EXPECT_EQ(s["status"], "success");
  EXPECT_EQ(s["termination"], "max_views");

  // The same mission flown by the simulated executor at the same seed and noise (mocap).
  std::string cfg = slurp(test::sourcePath("configs/ros_sim.yaml"));
  cfg = cfg.substr(0, cfg.find("executor:")) + "executor:\n  type: sim_uav\n  positioning: mocap\n" +
        cfg.substr(cfg.find("modeler:"));
  std::ofstream(ros.dir() + "/sim.yaml") << cfg;
  Process sim({std::string(VANTAGE_CLI), "--log-level", "warn", "run", ros.dir() + "/sim.yaml", "--out",
               ros.dir() + "/sim_run"},
              ros.dir() + "/sim_run.log");
  ASSERT_EQ(sim.wait(300).value_or(-1), 0) << sim.output();
  const auto r = summaryOf(ros.dir() + "/sim_run");
  const double unknown_ros = s["unknown_cells_final"], unknown_sim = r["unknown_cells_final"];
  const double cov_ros = s["lenient_coverage"], cov_sim = r["lenient_coverage"];
  EXPECT_NEAR(unknown_ros, unknown_sim, 0.10 * unknown_sim);
  EXPECT_NEAR(cov_ros, cov_sim, 0.10 * cov_sim);
  EXPECT_GT(cov_ros, 0.5);
  // Lenient coverage saturates; the strict recall of the main clouds at 5 mm does not.
  const double recall_ros = s["views"]["recall_5mm"], recall_sim = r["views"]["recall_5mm"];
  EXPECT_NEAR(recall_ros, recall_sim, 0.10 * recall_sim);
  EXPECT_GT(recall_ros, 0.3);

  // Every capture: a stamp from the camera's topic, and the pose the pose topic gave then.
  const auto caps = readCaptureLog(ros.dir() + "/run");
  const auto published = readCloudLog(ros.clouds());
  ASSERT_FALSE(caps.empty());
  int mains = 0;
  for (const auto& c : caps) {
    mains += c.capture.kind == CaptureKind::Main;
    EXPECT_FALSE(c.T_world_camera_true.has_value());  // a real UAV knows no truth
    EXPECT_GT(c.capture.stamp_s, t0);
    EXPECT_LT(c.capture.stamp_s, t1);
    const CloudRow* row = nullptr;
    for (const auto& p : published)
      if (std::abs(p.stamp - c.capture.stamp_s) < 1e-6) row = &p;
    ASSERT_NE(row, nullptr) << "capture stamped " << c.capture.stamp_s << " is no cloud ros-sim published";
    EXPECT_LT((c.capture.T_world_camera_estimated.translation() - row->est).norm(), 1e-4);
  }
  EXPECT_EQ(mains, 5);

  // The setpoint stream: at least 20 Hz in every second of the mission, flying or capturing.
  const auto sp = readSetpoints(ros.setpoints());
  ASSERT_GT(sp.size(), 100u);
  double worst_gap = 0;
  for (std::size_t i = 1; i < sp.size(); ++i) worst_gap = std::max(worst_gap, sp[i].t - sp[i - 1].t);
  int worst_window = 1 << 30;
  for (double w = sp.front().t; w + 1.0 <= sp.back().t; w += 0.25) {
    int n = 0;
    for (const auto& p : sp) n += p.t >= w && p.t < w + 1.0;
    worst_window = std::min(worst_window, n);
  }
  EXPECT_GE(worst_window, 20) << "fewest setpoints in a 1 s window (largest gap " << worst_gap << " s)";
  EXPECT_LT(worst_gap, 0.5) << "PX4 leaves offboard mode below 2 Hz";
  const double mean_hz = double(sp.size() - 1) / (sp.back().t - sp.front().t);
  EXPECT_GT(mean_hz, 27.0);  // 30 Hz configured
  std::printf(
      "[ros] %zu setpoints, mean %.1f Hz, fewest in 1 s: %d, largest gap %.3f s; unknown %g vs %g, "
      "coverage %.3f vs %.3f, recall at 5 mm %.3f vs %.3f\n",
      sp.size(), mean_hz, worst_window, worst_gap, unknown_ros, unknown_sim, cov_ros, cov_sim, recall_ros, recall_sim);

  // The bag: rosbag reads it back, with every topic.
  ASSERT_TRUE(fs::exists(ros.dir() + "/flight.bag"));
  EXPECT_FALSE(fs::exists(ros.dir() + "/flight.bag.active"));
  const std::string info_log = ros.dir() + "/info.log";
  Process info({"rosbag", "info", ros.dir() + "/flight.bag"}, info_log);
  ASSERT_EQ(info.wait(60).value_or(-1), 0) << info.output();
  const std::string text = info.output();
  for (const char* topic : {"/mavros/setpoint_position/local", "/mavros/local_position/pose", "/camera/depth/points"})
    EXPECT_NE(text.find(topic), std::string::npos) << text;
  const std::string cloud_line = text.substr(text.find("/camera/depth/points"));
  EXPECT_NE(cloud_line.find(std::to_string(caps.size()) + " msg"), std::string::npos) << text;
}

TEST(RosExecutor, ASilentPoseTopicHoldsTheUavAndEndsWithWhatWasCollected) {
  RosWorld ros("ros_silent", {"--silence-pose-after", "3"});
  auto mission = ros.startMission("run");
  ASSERT_EQ(mission->wait(300).value_or(-1), 0) << mission->output();
  const auto s = summaryOf(ros.dir() + "/run");
  EXPECT_EQ(s["status"], "success");
  EXPECT_EQ(s["termination"], "execution_aborted");
  EXPECT_NE(s["reason"].get<std::string>().find("no pose on /mavros/local_position/pose"), std::string::npos)
      << s["reason"];
  EXPECT_TRUE(fs::exists(ros.dir() + "/run/iterations.csv"));
  expectHoldAtTheEnd(readSetpoints(ros.setpoints()), s["reason"]);
}

TEST(RosExecutor, AWaypointNeverReachedHoldsWhereTheUavIs) {
  RosWorld ros("ros_frozen", {"--freeze-after", "2.5"});
  auto mission = ros.startMission("run", {"executor.waypoint_timeout_s=3"});
  ASSERT_EQ(mission->wait(300).value_or(-1), 0) << mission->output();
  const auto s = summaryOf(ros.dir() + "/run");
  EXPECT_EQ(s["termination"], "execution_aborted");
  EXPECT_NE(s["reason"].get<std::string>().find("not reached within waypoint_timeout_s"), std::string::npos)
      << s["reason"];
  const Eigen::Vector3d hold = expectHoldAtTheEnd(readSetpoints(ros.setpoints()), s["reason"]);
  // The hold is where the frozen UAV is, not where it was going.
  const auto published = readCloudLog(ros.clouds());
  ASSERT_FALSE(published.empty());
  EXPECT_LT((hold - published.back().est).norm(), 1e-6);
}

TEST(RosExecutor, SigintDuringAFlightHoldsAndWritesWhatWasCollected) {
  RosWorld ros("ros_sigint");
  auto mission = ros.startMission("run");
  // Flying: a setpoint away from the first one (the hold at take-off).
  ASSERT_TRUE(waitUntil(
      [&] {
        const auto sp = readSetpoints(ros.setpoints());
        return !sp.empty() && std::hypot(sp.back().x - sp.front().x, sp.back().y - sp.front().y) > 0.05;
      },
      120))
      << mission->output();
  mission->signal(SIGINT);
  ASSERT_EQ(mission->wait(120).value_or(-1), 130) << mission->output();
  const auto s = summaryOf(ros.dir() + "/run");
  EXPECT_EQ(s["status"], "interrupted");
  EXPECT_NE(s["reason"].get<std::string>().find("stopped by the user"), std::string::npos) << s["reason"];
  EXPECT_TRUE(fs::exists(ros.dir() + "/run/iterations.csv"));
  expectHoldAtTheEnd(readSetpoints(ros.setpoints()), s["reason"]);
}

TEST(RosExecutor, APathLeavingTheGeofenceIsRefusedBeforeASetpointIsSent) {
  RosWorld ros("ros_fence");
  WorldModel map;
  // The UAV starts at the ros_sim config's take-off view (ros-sim says where); the fence is a
  // 2 m box around it.
  Eigen::Vector3d start;
  const std::string said = ros.simOutput();
  ASSERT_EQ(
      std::sscanf(said.c_str() + said.find("UAV at ("), "UAV at (%lf, %lf, %lf)", &start.x(), &start.y(), &start.z()),
      3)
      << said;
  const PlanningContext ctx = test::makeContext(
      map, Box3d(start - Eigen::Vector3d(1, 1, 0.1), start + Eigen::Vector3d(1, 1, 2)), View(start, 0, 0));
  auto e = test::makeExecutor(ctx, "ros", nullptr, "{master_uri: " + ros.uri() + ", settle_s: 0.1}");
  EXPECT_LT((e->currentView().position_m - start).norm(), 0.01);
  const View inside(start + Eigen::Vector3d(-0.5, 0, 0.5), kPi, deg2rad(30.5));
  const View outside(start + Eigen::Vector3d(-1.5, 0, 0.5), kPi, deg2rad(30.5));
  const ExecutionResult refused = e->execute({inside, outside}, 0);
  EXPECT_EQ(refused.status, ExecutionStatus::Aborted);
  EXPECT_NE(refused.message.find("waypoint 1"), std::string::npos) << refused.message;
  EXPECT_NE(refused.message.find("outside the geofence"), std::string::npos) << refused.message;
  EXPECT_TRUE(refused.captures.empty());
  // Not even the path's first, valid waypoint was sent.
  for (const auto& sp : readSetpoints(ros.setpoints())) EXPECT_LT(std::hypot(sp.x - start.x(), sp.y - start.y()), 0.01);
  // A path inside the fence flies, and ends with the main cloud at its view.
  const ExecutionResult flown = e->execute({inside}, 0);
  ASSERT_EQ(flown.status, ExecutionStatus::Success) << flown.message;
  ASSERT_EQ(flown.captures.size(), 1u);
  EXPECT_EQ(flown.captures[0].kind, CaptureKind::Main);
  EXPECT_FALSE(flown.captures[0].points_camera.empty());
  EXPECT_LT((e->currentView().position_m - inside.position_m).norm(), 0.05);
  EXPECT_GT(flown.path_length_m, 0.4);
}
