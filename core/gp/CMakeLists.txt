# GP core: kernels, GP regression, GPDM learning, model files (paper 3.1, 3.2).
target_sources(hgpt_core PRIVATE
  kernels.cc
  linalg.cc
  optimizer.cc
  gp_regression.cc
  gpdm.cc
  model_archive.cc
  model_io.cc
  pca.cc
  sparse.cc
)
