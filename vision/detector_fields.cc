#include "vision/detector_fields.h"

namespace hgpt::vision {
namespace {

OptionTable<DetectorOptions> BuildDetectorFields() {
  using O = DetectorOptions;
  OptionTable<O> t;
  const std::string s = "detector";
  // The flag of every field is --detector-<key with dashes>.
  auto add = [&](const char* key, const char* help, auto access, OptionGuiRange gui = {}) {
    std::string flag = std::string("detector-") + key;
    for (char& c : flag) c = c == '_' ? '-' : c;
    t.fields.push_back(MakeOptionField<O>(s, key, flag, help, access, gui));
  };
  add("working_height_px",
      "frames taller than this are scaled down to it before detection, outputs mapped back (0: full size; else >= 120)",
      [](auto& o) -> auto& { return o.working_height_px; }, {0, 2160, false, "full size"});
  t.fields.push_back(MakeChoiceField<O>(s, "background_method", "detector-background-method",
                                        "background subtraction: mog2 or knn",
                                        [](auto& o) -> auto& { return o.background_method; },
                                        {{"mog2", static_cast<int>(BackgroundMethod::kMog2)},
                                         {"knn", static_cast<int>(BackgroundMethod::kKnn)}}));
  add("history", "frames of history of the background model", [](auto& o) -> auto& { return o.history; });
  add("mog2_var_threshold", "MOG2: squared Mahalanobis distance to match the model",
      [](auto& o) -> auto& { return o.mog2_var_threshold; }, {1.0, 100.0});
  add("knn_dist2_threshold", "KNN: squared distance to match a sample",
      [](auto& o) -> auto& { return o.knn_dist2_threshold; });
  add("detect_shadows", "mark shadows so that they are dropped", [](auto& o) -> auto& { return o.detect_shadows; },
      {0, 1});
  add("shadow_threshold", "with detect_shadows: a pixel darker than its background, but at least this fraction as bright and at its chroma, is shadow",
      [](auto& o) -> auto& { return o.shadow_threshold; }, {0.3, 0.95});
  add("warmup_frames", "first frames that only train the background (start on the empty scene)",
      [](auto& o) -> auto& { return o.warmup_frames; }, {0, 200});
  add("warmup_learning_rate", "learning rate during the warm-up (-1: automatic)",
      [](auto& o) -> auto& { return o.warmup_learning_rate; });
  add("learning_rate", "learning rate after the warm-up (-1: automatic)",
      [](auto& o) -> auto& { return o.learning_rate; });
  add("clip_background", "a video file or image folder starts from its own background, the mode of frames sampled over it (no warm-up)",
      [](auto& o) -> auto& { return o.clip_background; }, {0, 1});
  add("clip_background_frames", "frames sampled over the clip for its background (3-200)",
      [](auto& o) -> auto& { return o.clip_background_frames; }, {3, 200});
  add("clip_background_clean_threshold",
      "a sampled pixel this far from the background (levels) is a person or shadow, not background",
      [](auto& o) -> auto& { return o.clip_background_clean_threshold; }, {5.0, 100.0});
  add("compensate_exposure", "undo global brightness changes before subtraction",
      [](auto& o) -> auto& { return o.compensate_exposure; }, {0, 1});
  add("repair_ghosts",
      "make background a region whose outline is an edge of the background image but not of the frame (a ghost of someone gone)",
      [](auto& o) -> auto& { return o.repair_ghosts; }, {0, 1});
  add("mask_ghosts", "a region the ghost check finds a ghost is not foreground until the next check, repaired or not",
      [](auto& o) -> auto& { return o.mask_ghosts; }, {0, 1});
  add("ghost_check_interval", "frames between two ghost checks (>= 1)",
      [](auto& o) -> auto& { return o.ghost_check_interval; }, {1, 60});
  add("ghost_confirm_checks", "checks in a row that find a region a ghost before it is repaired (>= 1)",
      [](auto& o) -> auto& { return o.ghost_confirm_checks; }, {1, 20});
  add("background_height_px",
      "the background model runs on the working image scaled down to at most this height, its mask scaled back up (0: the working size; else >= 60; cost ~ its square)",
      [](auto& o) -> auto& { return o.background_height_px; }, {0, 480, false, "working size"});
  add("foreground_threshold", "raw-mask values of at least this are foreground (1-255)",
      [](auto& o) -> auto& { return o.foreground_threshold; }, {1, 255});
  add("open_kernel_px", "opening kernel side that removes specks, px (0: off)",
      [](auto& o) -> auto& { return o.open_kernel_px; }, {0, 15});
  add("close_kernel_px", "closing kernel side that joins fragments, px (0: off)",
      [](auto& o) -> auto& { return o.close_kernel_px; }, {0, 31});
  add("fill_holes", "fill holes inside blobs", [](auto& o) -> auto& { return o.fill_holes; }, {0, 1});
  add("min_blob_area_px", "blobs smaller than this are noise, px",
      [](auto& o) -> auto& { return o.min_blob_area_px; }, {10.0, 10000.0, true});
  add("several_blobs_min_fraction", "a second blob this large (fraction of the largest) is another person",
      [](auto& o) -> auto& { return o.several_blobs_min_fraction; });
  add("follow_target", "follow one person over frames (position, size, colour) instead of the largest blob",
      [](auto& o) -> auto& { return o.follow_target; }, {0, 1});
  add("target_x_px", "the first target is the blob nearest this point: x, px (negative: the largest blob)",
      [](auto& o) -> auto& { return o.target_x_px; });
  add("target_y_px", "the first target is the blob nearest this point: y, px (negative: the largest blob)",
      [](auto& o) -> auto& { return o.target_y_px; });
  add("target_gate_heights", "a blob this far from the target's predicted position is not it (target heights)",
      [](auto& o) -> auto& { return o.target_gate_heights; }, {0.1, 2.0});
  add("target_max_area_ratio", "a blob this many times larger than the target that covers it and another blob holds both",
      [](auto& o) -> auto& { return o.target_max_area_ratio; }, {1.05, 4.0});
  add("target_max_colour_distance", "a blob whose colours are this far from the target's is not it (0-1)",
      [](auto& o) -> auto& { return o.target_max_colour_distance; }, {0.1, 1.0});
  add("target_colour_weight", "weight of the colour distance in the target's association cost",
      [](auto& o) -> auto& { return o.target_colour_weight; }, {0.0, 10.0});
  add("target_max_missed_frames", "frames the target may go unmatched before it is acquired afresh",
      [](auto& o) -> auto& { return o.target_max_missed_frames; }, {0, 300});
  add("contour_samples", "contour points resampled for the star skeleton",
      [](auto& o) -> auto& { return o.contour_samples; });
  add("smoothing_window", "moving average on the distance signal, samples (odd)",
      [](auto& o) -> auto& { return o.smoothing_window; });
  add("min_peak_prominence", "a star-skeleton peak's prominence, fraction of the blob height",
      [](auto& o) -> auto& { return o.min_peak_prominence; }, {0.005, 0.3});
  add("full_confidence_prominence", "prominence that gives confidence 1, fraction of the blob height",
      [](auto& o) -> auto& { return o.full_confidence_prominence; });
  add("head_min_above_centroid", "head at least this far above the centroid (blob heights)",
      [](auto& o) -> auto& { return o.head_min_above_centroid; });
  add("head_max_axis_offset", "head within this distance of the body axis (blob heights)",
      [](auto& o) -> auto& { return o.head_max_axis_offset; });
  add("head_max_below_top", "head within this distance of the blob top (blob heights)",
      [](auto& o) -> auto& { return o.head_max_below_top; });
  add("feet_min_below_centroid", "feet at least this far below the centroid (blob heights)",
      [](auto& o) -> auto& { return o.feet_min_below_centroid; });
  add("hand_min_distance", "hands at least this far from the centroid (blob heights)",
      [](auto& o) -> auto& { return o.hand_min_distance; });
  add("hand_min_distance_from_head", "hands at least this far from the head (blob heights; 0: off)",
      [](auto& o) -> auto& { return o.hand_min_distance_from_head; });
  add("pelvis_height_fraction", "pelvis this fraction of the way from the head top to the blob bottom",
      [](auto& o) -> auto& { return o.pelvis_height_fraction; }, {0.3, 0.7});
  add("max_jump", "a point farther than this from its prediction is another point (blob heights)",
      [](auto& o) -> auto& { return o.max_jump; }, {0.05, 1.0});
  add("max_track_gap_frames", "a label unseen this many frames is assigned afresh",
      [](auto& o) -> auto& { return o.max_track_gap_frames; });
  add("head_on_top_row_max_width", "a tip on the top row stays a head candidate when the silhouette there is at most this wide (blob heights; 0: never)",
      [](auto& o) -> auto& { return o.head_on_top_row_max_width; }, {0.0, 0.5});
  add("top_row_head_confidence", "confidence factor of a head on the top row (it may reach above the picture)",
      [](auto& o) -> auto& { return o.top_row_head_confidence; }, {0.05, 1.0});
  add("no_pelvis_when_cut", "no pelvis from a blob cut by the side or bottom of the image (a body partly out of the picture)",
      [](auto& o) -> auto& { return o.no_pelvis_when_cut; }, {0, 1});
  add("no_feet_when_cut_below", "no feet from a blob cut by the bottom of the image (its lowest tips are hands or cut legs)",
      [](auto& o) -> auto& { return o.no_feet_when_cut_below; }, {0, 1});
  add("pelvis_from_shape", "pelvis from where the legs split, anchored by the head top (else the fixed fraction)",
      [](auto& o) -> auto& { return o.pelvis_from_shape; }, {0, 1});
  add("kalman_measurement_sigma", "a star-skeleton tip's noise in the extremity filters (blob heights)",
      [](auto& o) -> auto& { return o.kalman_measurement_sigma; }, {0.005, 0.1});
  add("kalman_acceleration_sigma", "an extremity's acceleration noise (blob heights per frame^2)",
      [](auto& o) -> auto& { return o.kalman_acceleration_sigma; }, {0.005, 0.1});
  add("kalman_initial_velocity_sigma", "an extremity's velocity spread when its filter starts (blob heights per frame)",
      [](auto& o) -> auto& { return o.kalman_initial_velocity_sigma; }, {0.01, 0.2});
  add("kalman_gate_chi2", "a peak beyond this squared Mahalanobis distance from its prediction is not taken",
      [](auto& o) -> auto& { return o.kalman_gate_chi2; }, {2.0, 50.0});
  add("predicted_frames", "frames a missed extremity is reported at its prediction, at lower confidence (0: off)",
      [](auto& o) -> auto& { return o.predicted_frames; }, {0, 5});
  return t;
}

}  // namespace

const OptionTable<DetectorOptions>& DetectorFields() {
  static const OptionTable<DetectorOptions> table = BuildDetectorFields();
  return table;
}

}  // namespace hgpt::vision
