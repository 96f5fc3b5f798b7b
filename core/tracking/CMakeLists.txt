target_sources(hgpt_core PRIVATE
  latent_map.cc
  likelihood.cc
  model_set.cc
  model_set_io.cc
  resampling.cc
  tracker.cc
  tracker_fields.cc
  view_modes.cc
  view_prior.cc
  view_transition.cc
)
