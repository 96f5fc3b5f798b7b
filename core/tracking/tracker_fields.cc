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
  add(MakeOptionField<O>(tr, "scale_noise", "scale-noise", "random walk of ln S per frame",
                         [](auto& o) -> auto& { return o.scale_noise; }, {0.0, 0.2}));
  add(MakeOptionField<O>(tr, "sigma_px", "sigma", "likelihood sigma of eq. 23, pixels",
                         [](auto& o) -> auto& { return o.likelihood.sigma_px; }, {0.5, 40.0}));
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
  add(MakeOptionField<O>(tr, "focal_px", "focal",
                         "camera focal length in pixels (translation part of the view change; 0: ignored)",
                         [](auto& o) -> auto& { return o.focal_px; }));
  add(MakeOptionField<O>(tr, "default_scale_px_per_m", "default-scale",
                         "scale S when the first frame shows fewer than two extremities, px/m",
                         [](auto& o) -> auto& { return o.default_scale_px_per_m; }));
  add(MakeOptionField<O>(tr, "max_threads", "threads", "particle threads (0: all cores; results do not depend on it)",
                         [](auto& o) -> auto& { return o.max_threads; }));
  add(MakeOptionField<O>(tr, "pelvis_anchor", "pelvis-anchor",
                         "measure points from the observed pelvis (paper eq. 23); false: pelvis as one more point",
                         [](auto& o) -> auto& { return o.pelvis_anchor; }, {0, 1}));
  add(MakeOptionField<O>(tr, "motion_switch_probability", "motion-switch",
                         "per-frame probability that a particle moves to another motion of the set",
                         [](auto& o) -> auto& { return o.motion_switch_probability; }, {0.0, 1.0}));
  const char* vp = "view_prior";
  add(MakeOptionField<O>(vp, "theta_deg", "", "azimuth of the view prior, degrees (0 = front, 180 = back)",
                         [](auto& o) -> auto& { return o.initial_view.theta_deg; }, {0.0, 359.0}));
  add(MakeOptionField<O>(vp, "phi_deg", "", "elevation of the view prior, degrees",
                         [](auto& o) -> auto& { return o.initial_view.phi_deg; }, {-90.0, 90.0}));
  add(MakeOptionField<O>(vp, "spread_deg", "view-spread", "std of the initial view prior, degrees",
                         [](auto& o) -> auto& { return o.initial_view_spread_deg; }, {0.0, 90.0}));
  return t;
}

}  // namespace

const OptionTable<TrackerOptions>& TrackerFields() {
  static const OptionTable<TrackerOptions> table = BuildTrackerFields();
  return table;
}

}  // namespace hgpt
