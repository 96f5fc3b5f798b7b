// track_walk MODEL.hgpm SKELETON.asf MOTION.amc: what a program that links
// HGPTrack writes to track a walker. It loads a model set, turns ten frames
// of a mocap trial into the 2-D observations a camera behind the walker
// would give, feeds them to the hierarchical tracker and prints each pose.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <stdexcept>

#include "core/eval/synthetic.h"
#include "core/mocap/asf_amc.h"
#include "core/tracking/model_set_io.h"
#include "core/tracking/tracker.h"

int main(int argc, char** argv) try {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s MODEL.hgpm SKELETON.asf MOTION.amc\n", argv[0]);
    return 2;
  }
  const hgpt::HierarchicalModelSet models = hgpt::LoadModelSet(argv[1]);
  const hgpt::Motion motion = hgpt::Subsample(hgpt::ReadAmc(argv[3], hgpt::ReadAsf(argv[2])), models.fps);
  hgpt::SyntheticOptions camera;  // the view from behind, 200 px per metre
  const hgpt::SyntheticClip clip = hgpt::MakeSyntheticClip(motion, 0, 10, camera);

  hgpt::TrackerOptions options;
  options.initial_view = camera.view;
  const auto tracker = hgpt::MakeTracker(hgpt::TrackerKind::kHierarchical, models, options);
  const auto& columns = models.layout.names;  // the y_all columns, "lfemur.rx" is the left hip's flexion
  const long hip = std::find(columns.begin(), columns.end(), "lfemur.rx") - columns.begin();
  if (hip == static_cast<long>(columns.size())) throw std::runtime_error("the model set has no lfemur.rx column");
  for (const hgpt::FrameObservation& frame : clip.observations.frames) {
    const hgpt::PoseEstimate pose = tracker->Step(frame);
    std::printf("frame %llu: view theta %.1f phi %.1f deg, left hip %.1f deg (truth %.1f)\n",
                static_cast<unsigned long long>(pose.frame_index), pose.view.theta_deg, pose.view.phi_deg,
                pose.y_all[hip], clip.y_all_truth(pose.frame_index, hip));
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "track_walk: error: %s\n", e.what());
  return 1;
}
