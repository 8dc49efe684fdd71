// Stage 4: metrics against the ground truth, only where one exists.
#include <cmath>

#include "stages.hpp"
#include "vantage/evaluation.hpp"
#include "vantage/parallel.hpp"

namespace vantage::mission {

namespace {
double rotationAngle(const Eigen::Matrix3d& R) { return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0)); }
}  // namespace

// The strict thresholds (5 and 10 mm) are those of reconstruction benchmarks at this object size.
GroundTruthEvaluation::GroundTruthEvaluation(const sim::Scene& scene, const TargetVolume& target, const WorldModel& map,
                                             int threads)
    : scene_(scene),
      near_target_(target.box()),
      resolution_m_(map.resolution()),
      threads_(threads),
      samples_(sampleSurface(scene.targetMesh(), 20000, 12345)),
      views_(scene, samples_, {0.005, 0.010}, threads) {
  near_target_.extend(near_target_.min() - Eigen::Vector3d::Constant(2 * resolution_m_));
  near_target_.extend(near_target_.max() + Eigen::Vector3d::Constant(2 * resolution_m_));
  // The cells a solid target hides from every view: wholly inside it, no surface within the
  // cell's circumscribed sphere (a cell the surface crosses holds the points that hit it). Only
  // those in the target's bounds are tested, so a large target volume around a thin object costs
  // what the object's bounds hold.
  const sim::Mesh& mesh = scene.targetMesh();
  closed_target_ = isClosedSurface(mesh);
  if (!closed_target_) return;
  const Box3d bounds = mesh.bounds().intersection(target.box());
  if (bounds.isEmpty()) return;
  sim::Scene solid;
  solid.add({"target", mesh, true});
  solid.build();
  const std::vector<Eigen::Vector3d> centres = map.cellCentres(bounds);
  const double half_diagonal = 0.5 * std::sqrt(3.0) * resolution_m_;
  std::vector<char> inside(centres.size(), 0);
  parallelFor(centres.size(), threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i)
      inside[i] =
          solid.encloses(centres[i]) && std::isinf(solid.distanceToSurface(centres[i].cast<float>(), half_diagonal));
  });
  for (std::size_t i = 0; i < centres.size(); ++i)
    if (inside[i]) interior_.push_back(centres[i].cast<float>());  // a cell centre is a float
}

std::optional<std::size_t> GroundTruthEvaluation::interiorCells() const {
  return closed_target_ ? std::optional<std::size_t>(interior_.size()) : std::nullopt;
}

std::optional<std::size_t> GroundTruthEvaluation::unknownInside(const WorldModel& map) const {
  if (!closed_target_) return std::nullopt;
  // Millions of cells inside a building-sized target: counted on the threads, in chunks.
  constexpr std::size_t kChunk = 65536;
  std::vector<std::size_t> unknown((interior_.size() + kChunk - 1) / kChunk, 0);
  parallelFor(unknown.size(), threads_, [&](std::size_t begin, std::size_t end) {
    for (std::size_t c = begin; c < end; ++c)
      for (std::size_t i = c * kChunk; i < std::min(interior_.size(), (c + 1) * kChunk); ++i)
        unknown[c] += !map.isObserved(interior_[i].cast<double>());
  });
  std::size_t n = 0;
  for (const std::size_t u : unknown) n += u;
  return n;
}

std::vector<Eigen::Vector3f> GroundTruthEvaluation::nearTarget(const std::vector<Eigen::Vector3f>& points) const {
  std::vector<Eigen::Vector3f> near;
  for (const auto& p : points)
    if (near_target_.contains(p.cast<double>())) near.push_back(p);
  return near;
}

void GroundTruthEvaluation::addCaptures(const std::vector<Capture>& captures, const std::vector<Pose>& true_poses,
                                        IterationRecord& row) {
  // Only this batch's points are searched: a sample once covered stays covered, so the cost
  // grows with the new clouds, not with everything captured so far.
  std::vector<Eigen::Vector3f> all, main;
  for (std::size_t k = 0; k < captures.size(); ++k) {
    const Pose& T = true_poses.empty() ? captures[k].T_world_camera_estimated : true_poses[k];
    const auto near = nearTarget(toWorld(captures[k].points_camera, T));
    all.insert(all.end(), near.begin(), near.end());
    if (captures[k].kind == CaptureKind::Main) main.insert(main.end(), near.begin(), near.end());
  }
  row.lenient_coverage = shareOfSamples(markCovered(samples_, all, resolution_m_, covered_, threads_));
  views_.add(main);
  row.views_5mm = views_.result(0);
  row.views_10mm = views_.result(1);
}

void GroundTruthEvaluation::finalMetrics(const std::vector<Eigen::Vector3f>* model, const sim::Mesh* mesh,
                                         MissionSummary& s) const {
  s.lenient_coverage = shareOfSamples(std::size_t(std::count(covered_.begin(), covered_.end(), char(1))));
  s.views_5mm = views_.result(0);
  s.views_10mm = views_.result(1);
  if (!model || model->empty()) return;
  // Accuracy against every true surface near the target (the stand's top is real, too).
  sim::Mesh all;
  for (const auto& o : scene_.objects()) all.append(o.mesh);
  std::vector<Eigen::Vector3f> surface;
  for (const auto& p : sampleSurface(all, 400000, 54321))
    if (near_target_.contains(p.cast<double>())) surface.push_back(p);
  // The F-scores of `scored` at 5 and 10 mm; the accuracy and completeness of `points`.
  const auto measure = [&](const std::vector<Eigen::Vector3f>& scored, const std::vector<Eigen::Vector3f>& points,
                           auto& at_5mm, auto& at_10mm, auto& accuracy, auto& completeness) {
    FScoreAccumulator f(scene_, samples_, {0.005, 0.010}, threads_);
    f.add(scored);
    at_5mm = f.result(0);
    at_10mm = f.result(1);
    accuracy = meanNearestDistance(points, surface, threads_);
    completeness = meanNearestDistance(samples_, points, threads_);
  };
  measure(nearTarget(*model), *model, s.model_5mm, s.model_10mm, s.model_accuracy_m, s.model_completeness_m);
  s.model_chamfer_m = 0.5 * (*s.model_accuracy_m + *s.model_completeness_m);
  if (!mesh) return;
  // As many samples as the ground truth's per square metre would be more on a large mesh; 100,000
  // put one every ~2 mm on a 0.3 m object, below the 5 mm threshold.
  const std::vector<Eigen::Vector3f> on_mesh = sampleSurface(*mesh, 100000, 6789);
  if (on_mesh.empty()) return;
  measure(on_mesh, on_mesh, s.mesh_5mm, s.mesh_10mm, s.mesh_accuracy_m, s.mesh_completeness_m);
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
      r.prior_point_error_m = meanPointDisplacement(captures[k].points_camera, prior, t);
      r.refined_point_error_m = meanPointDisplacement(captures[k].points_camera, refined, t);
    }
    out.push_back(r);
  }
  return out;
}

void meanPoseErrors(MissionSummary& s) {
  // Record member -> summary member, one pair per error.
  using Field = std::optional<double>;
  constexpr std::pair<Field RegistrationRecord::*, Field MissionSummary::*> kMeans[] = {
      {&RegistrationRecord::prior_error_m, &MissionSummary::prior_error_m},
      {&RegistrationRecord::refined_error_m, &MissionSummary::refined_error_m},
      {&RegistrationRecord::prior_error_deg, &MissionSummary::prior_error_deg},
      {&RegistrationRecord::refined_error_deg, &MissionSummary::refined_error_deg},
      {&RegistrationRecord::prior_point_error_m, &MissionSummary::prior_point_error_m},
      {&RegistrationRecord::refined_point_error_m, &MissionSummary::refined_point_error_m}};
  for (const auto& [from, to] : kMeans) {
    double sum = 0.0;
    std::size_t n = 0;
    for (const RegistrationRecord& r : s.registrations)
      if (r.*from) sum += *(r.*from), ++n;
    if (n > 0) s.*to = sum / double(n);
  }
}

}  // namespace vantage::mission
