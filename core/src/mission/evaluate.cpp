// Stage 4: metrics against the ground truth, only where one exists.
#include "stages.hpp"
#include "vantage/evaluation.hpp"

namespace vantage::mission {

namespace {
double rotationAngle(const Eigen::Matrix3d& R) { return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0)); }
}  // namespace

GroundTruthEvaluation::GroundTruthEvaluation(const sim::Scene& scene, const TargetVolume& target, double resolution_m)
    : scene_(scene), near_target_(target.box()), resolution_m_(resolution_m) {
  const sim::Mesh& truth = scene.targetMesh();
  if (!truth.triangles.empty()) samples_ = sampleSurface(truth, 20000, 12345);
  near_target_.extend(near_target_.min() - Eigen::Vector3d::Constant(2 * resolution_m));
  near_target_.extend(near_target_.max() + Eigen::Vector3d::Constant(2 * resolution_m));
}

double GroundTruthEvaluation::addCaptures(const std::vector<Capture>& captures, const std::vector<Pose>& true_poses) {
  // Only this batch's points are searched: a sample once covered stays covered, so the cost
  // grows with the new clouds, not with everything captured so far.
  if (samples_.empty()) return 0.0;
  std::vector<Eigen::Vector3f> near;
  for (std::size_t k = 0; k < captures.size() && k < true_poses.size(); ++k)
    for (const auto& p : toWorld(captures[k].points_camera, true_poses[k]))
      if (near_target_.contains(p.cast<double>())) near.push_back(p);
  return double(markCovered(samples_, near, resolution_m_, covered_)) / double(samples_.size());
}

void GroundTruthEvaluation::modelMetrics(const std::vector<Eigen::Vector3f>& model, MissionSummary& s) const {
  if (model.empty() || samples_.empty()) return;
  // Accuracy against every true surface near the target (the stand's top is real, too).
  sim::Mesh all;
  for (const auto& o : scene_.objects()) all.append(o.mesh);
  std::vector<Eigen::Vector3f> surface;
  for (const auto& p : sampleSurface(all, 400000, 54321))
    if (near_target_.contains(p.cast<double>())) surface.push_back(p);
  const SurfaceMetrics completeness = compareToGroundTruth(samples_, model, resolution_m_);
  const SurfaceMetrics accuracy = compareToGroundTruth(surface, model, resolution_m_);
  s.model_accuracy_m = accuracy.accuracy_m;
  s.model_completeness_m = completeness.completeness_m;
  s.model_chamfer_m = 0.5 * (*s.model_accuracy_m + *s.model_completeness_m);
}

std::vector<RegistrationRecord> registrationRecords(const ModelResult& model, const std::vector<Capture>& captures,
                                                    const std::vector<std::optional<Pose>>& truth) {
  std::vector<RegistrationRecord> out;
  for (const CloudRegistration& reg : model.registrations) {
    RegistrationRecord r;
    r.cloud = reg.index;
    r.kind = reg.kind;
    r.converged = reg.converged;
    const std::size_t k = std::size_t(reg.index);
    if (k < captures.size() && k < truth.size() && truth[k]) {
      const Pose& t = *truth[k];
      const Pose& prior = captures[k].T_world_camera_estimated;
      const Pose& refined = reg.T_world_camera_refined;
      r.prior_error_m = (prior.translation() - t.translation()).norm();
      r.refined_error_m = (refined.translation() - t.translation()).norm();
      r.prior_error_deg = rad2deg(rotationAngle(prior.linear().transpose() * t.linear()));
      r.refined_error_deg = rad2deg(rotationAngle(refined.linear().transpose() * t.linear()));
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace vantage::mission
