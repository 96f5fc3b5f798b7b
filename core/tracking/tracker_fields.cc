#include "core/tracking/tracker_fields.h"

namespace hgpt {
namespace {

OptionTable<TrackerOptions> BuildTrackerFields() {
  using O = TrackerOptions;
  OptionTable<O> t;
  auto add = [&t](OptionField<O> f) { t.fields.push_back(std::move(f)); };
  const char* tr = "tracker";
  add(MakeOptionField<O>(tr, "num_particles", "particles", "number of particles N",
                         [](auto& o) -> auto& { return o.num_particles; }, {10, 2000}));
  add(MakeOptionField<O>(tr, "seed", "seed", "seed of every random draw", [](auto& o) -> auto& { return o.seed; }));
  add(MakeOptionField<O>(tr, "latent_noise", "latent-noise", "latent transition noise (x mean training step)",
                         [](auto& o) -> auto& { return o.latent_noise; }, {0.0, 3.0}));
  add(MakeOptionField<O>(tr, "initial_latent_noise", "initial-latent-noise",
                         "latent spread at the start (x mean training step)",
                         [](auto& o) -> auto& { return o.initial_latent_noise; }, {0.0, 3.0}));
  add(MakeOptionField<O>(tr, "view_noise_deg", "view-noise", "view random walk per frame, degrees",
                         [](auto& o) -> auto& { return o.view_noise_deg; }, {0.0, 20.0}));
  add(MakeOptionField<O>(tr, "pose_mode_radius", "pose-mode-radius",
                         "the pose estimate is the mean of the particles' heaviest mode within this many mean training "
                         "steps (0: the mean of all, paper eq. 16; docs/design.md: The pose estimate)",
                         [](auto& o) -> auto& { return o.pose_mode_radius; }, {0.0, 20.0}));
  add(MakeOptionField<O>(tr, "pose_refine_radius", "pose-refine-radius",
                         "hierarchical: refine the lifted pose against the frame's points through the full-body model, held to the lift within this many mean training steps (0: off; docs/design.md: The refined pose)",
                         [](auto& o) -> auto& { return o.pose_refine_radius; }, {0.0, 10.0}));
  add(MakeOptionField<O>(tr, "scale_noise", "scale-noise", "random walk of ln S per frame",
                         [](auto& o) -> auto& { return o.scale_noise; }, {0.0, 0.2}));
  add(MakeOptionField<O>(tr, "sigma_px", "sigma",
                         "likelihood sigma of eq. 23, pixels (with --sigma-height above 0: only until a frame shows "
                         "the head and a foot)",
                         [](auto& o) -> auto& { return o.likelihood.sigma_px; }, {0.5, 40.0}));
  add(MakeOptionField<O>(tr, "sigma_height_fraction", "sigma-height",
                         "eq. 23's sigma as this fraction of the body's image height each frame (0: --sigma in pixels)",
                         [](auto& o) -> auto& { return o.sigma_height_fraction; }, {0.0, 0.5}));
  add(MakeOptionField<O>(tr, "sigma_floor_px", "sigma-floor",
                         "the smallest sigma --sigma-height gives, pixels",
                         [](auto& o) -> auto& { return o.sigma_floor_px; }, {0.1, 40.0}));
  add(MakeOptionField<O>(tr, "confidence_power", "confidence-power",
                         "eq. 23 weighs a point's squared residual by its confidence to this power (0: all alike)",
                         [](auto& o) -> auto& { return o.likelihood.confidence_power; }, {0.0, 4.0}));
  add(MakeOptionField<O>(tr, "confidence_relative", "confidence-relative",
                         "confidences only share a frame's evidence out among its points (weights sum to their count)",
                         [](auto& o) -> auto& { return o.likelihood.confidence_relative; }, {0, 1}));
  add(MakeOptionField<O>(tr, "swap_hands", "swap-hands", "eq. 23 also tries the hands swapped left/right",
                         [](auto& o) -> auto& { return o.likelihood.swap_hands; }, {0, 1}));
  add(MakeOptionField<O>(tr, "swap_feet", "swap-feet", "eq. 23 also tries the feet swapped left/right",
                         [](auto& o) -> auto& { return o.likelihood.swap_feet; }, {0, 1}));
  add(MakeOptionField<O>(tr, "resample_threshold", "resample-threshold",
                         "resample when the effective sample size falls below this fraction of N",
                         [](auto& o) -> auto& { return o.resample_threshold; }, {0.0, 1.0}));
  add(MakeOptionField<O>(tr, "min_points_to_start", "min-points-to-start",
                         "the filter starts at the first frame showing this many points",
                         [](auto& o) -> auto& { return o.min_points_to_start; }, {1, 6}));
  add(MakeOptionField<O>(tr, "fixed_view", "fixed-view", "keep the initial view (camera that follows the person)",
                         [](auto& o) -> auto& { return o.fixed_view; }, {0, 1}));
  add(MakeOptionField<O>(tr, "view_dynamics", "view-dynamics",
                         "move the view with the learned root motion (paper Fig. 9)",
                         [](auto& o) -> auto& { return o.view_dynamics; }, {0, 1}));
  add(MakeOptionField<O>(tr, "dynamics_at_frame_time", "dynamics-at-frame-time",
                         "advance the dynamics by the frames' own times at the models' rate (a 10 fps video steps 30 "
                         "fps models 3 frames per frame)",
                         [](auto& o) -> auto& { return o.dynamics_at_frame_time; }, {0, 1}));
  add(MakeOptionField<O>(tr, "rectify_to_ray", "rectify-to-ray",
                         "compare the points in a virtual camera that looks along the ray to the pelvis (a body off "
                         "the optical axis; needs a focal length)",
                         [](auto& o) -> auto& { return o.rectify_to_ray; }, {0, 1}));
  add(MakeOptionField<O>(tr, "focal_px", "focal",
                         "camera focal length in pixels (translation part of the view change; 0: from --assumed-fov)",
                         [](auto& o) -> auto& { return o.focal_px; }));
  add(MakeOptionField<O>(tr, "assumed_fov_deg", "assumed-fov",
                         "horizontal field of view assumed for a video without --focal, degrees (0: none)",
                         [](auto& o) -> auto& { return o.assumed_fov_deg; }, {0.0, 170.0}));
  add(MakeOptionField<O>(tr, "default_scale_px_per_m", "default-scale",
                         "scale S when the first frame shows fewer than two extremities, px/m",
                         [](auto& o) -> auto& { return o.default_scale_px_per_m; }));
  add(MakeOptionField<O>(tr, "max_threads", "threads", "particle threads (0: all cores; results do not depend on it)",
                         [](auto& o) -> auto& { return o.max_threads; }));
  add(MakeOptionField<O>(tr, "pelvis_anchor", "pelvis-anchor",
                         "measure points from the observed pelvis (paper eq. 23); false: pelvis as one more point",
                         [](auto& o) -> auto& { return o.pelvis_anchor; }, {0, 1}));
  add(MakeOptionField<O>(tr, "motion_switch_probability", "motion-switch",
                         "probability per model frame that a particle moves to another motion of the set",
                         [](auto& o) -> auto& { return o.motion_switch_probability; }, {0.0, 1.0}));
  const char* vp = "view_prior";
  add(MakeOptionField<O>(vp, "theta_deg", "", "azimuth of the view prior, degrees (0 = front, 180 = back)",
                         [](auto& o) -> auto& { return o.initial_view.theta_deg; }, {0.0, 359.0}));
  add(MakeOptionField<O>(vp, "phi_deg", "", "elevation of the view prior, degrees",
                         [](auto& o) -> auto& { return o.initial_view.phi_deg; }, {-90.0, 90.0}));
  add(MakeOptionField<O>(vp, "spread_deg", "view-spread", "std of the initial view prior, degrees",
                         [](auto& o) -> auto& { return o.initial_view_spread_deg; }, {0.0, 90.0}));
  // docs/design.md 4.1: the automatic start, the motion cue, the view modes.
  add(MakeOptionField<O>(vp, "automatic", "auto-view",
                         "no view prior: start from a search over the model set's view grid (track without --view)",
                         [](auto& o) -> auto& { return o.auto_view.enabled; }, {0, 1}));
  add(MakeOptionField<O>(vp, "search_sigma_factor", "view-search-sigma",
                         "the start search tempers eq. 23 by this factor on sigma",
                         [](auto& o) -> auto& { return o.auto_view.search_sigma_factor; }, {1.0, 10.0}));
  add(MakeOptionField<O>(vp, "uniform_fraction", "view-uniform-fraction",
                         "share of the automatic start drawn uniformly over the view grid",
                         [](auto& o) -> auto& { return o.auto_view.uniform_fraction; }, {0.0, 1.0}));
  add(MakeOptionField<O>(vp, "hold_frames", "view-hold-frames",
                         "model frames after an automatic start during which particles may jump to their mirror views",
                         [](auto& o) -> auto& { return o.auto_view.hold_frames; }, {0, 300}));
  add(MakeOptionField<O>(vp, "mirror_jump_probability", "view-mirror-jump",
                         "per-frame probability of that jump to the left/right mirror (360 - theta)",
                         [](auto& o) -> auto& { return o.auto_view.mirror_jump_probability; }, {0.0, 0.5}));
  add(MakeOptionField<O>(vp, "elevation_floor_deg", "view-elevation-floor",
                         "automatic start: views with the camera lower than this elevation are penalised, degrees",
                         [](auto& o) -> auto& { return o.auto_view.elevation_floor_deg; }, {-90.0, 90.0}));
  add(MakeOptionField<O>(vp, "elevation_sigma_deg", "view-elevation-sigma",
                         "std of that penalty below the floor, degrees (0: no elevation prior)",
                         [](auto& o) -> auto& { return o.auto_view.elevation_sigma_deg; }, {0.0, 45.0}));
  add(MakeOptionField<O>(vp, "motion_cue", "motion-cue",
                         "weigh views by the pelvis's image motion and the change of scale (static camera only)",
                         [](auto& o) -> auto& { return o.motion_cue.enabled; }, {0, 1}));
  add(MakeOptionField<O>(vp, "motion_window_s", "motion-window",
                         "seconds of the motion cue's velocity window",
                         [](auto& o) -> auto& { return o.motion_cue.window_s; }, {0.1, 5.0}));
  add(MakeOptionField<O>(vp, "motion_lateral_sigma", "motion-lateral-sigma",
                         "std of the lateral image rate, in units of the training walking speed",
                         [](auto& o) -> auto& { return o.motion_cue.lateral_sigma; }, {0.05, 3.0}));
  add(MakeOptionField<O>(vp, "motion_depth_sigma", "motion-depth-sigma",
                         "std of the depth rate (from d ln S), in units of the training walking speed",
                         [](auto& o) -> auto& { return o.motion_cue.depth_sigma; }, {0.05, 3.0}));
  add(MakeOptionField<O>(vp, "motion_vertical_sigma", "motion-vertical-sigma",
                         "std of the pelvis's vertical image rate, in units of the training walking speed "
                         "(0: leave it out, for a camera with roll)",
                         [](auto& o) -> auto& { return o.motion_cue.vertical_sigma; }, {0.0, 3.0}));
  add(MakeOptionField<O>(vp, "motion_nominal_distance_m", "motion-distance",
                         "camera distance for the depth rate when --focal is 0, metres",
                         [](auto& o) -> auto& { return o.motion_cue.nominal_distance_m; }, {0.5, 50.0}));
  add(MakeOptionField<O>(vp, "motion_speed_ratio_max", "motion-speed-ratio",
                         "the walker may be this many times faster or slower than the training walk",
                         [](auto& o) -> auto& { return o.motion_cue.speed_ratio_max; }, {1.0, 4.0}));
  add(MakeOptionField<O>(vp, "motion_min_speed", "motion-min-speed",
                         "image motion slower than this share of the training speed gives no cue",
                         [](auto& o) -> auto& { return o.motion_cue.min_speed; }, {0.0, 0.95}));
  add(MakeOptionField<O>(vp, "motion_slope_noise", "motion-slope-noise",
                         "add each image rate's own standard error over the window to its sigma (a small or far "
                         "person, a low frame rate: a weaker cue)",
                         [](auto& o) -> auto& { return o.motion_cue.slope_noise; }, {0, 1}));
  add(MakeOptionField<O>(vp, "mode_radius_deg", "view-mode-radius",
                         "radius of a view mode (the view posterior's clusters), degrees",
                         [](auto& o) -> auto& { return o.view_modes.radius_deg; }, {1.0, 90.0}));
  return t;
}

}  // namespace

const OptionTable<TrackerOptions>& TrackerFields() {
  static const OptionTable<TrackerOptions> table = BuildTrackerFields();
  return table;
}

}  // namespace hgpt
