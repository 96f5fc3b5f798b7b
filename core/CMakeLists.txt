# core: skeleton, mocap I/O, GP, GPDM, regression, particle filter, evaluation.
# Links Eigen, TBB and LBFGS++ only: no OpenCV, no GL (docs/style.md).
hgpt_add_module(core)
target_link_libraries(hgpt_core PUBLIC Eigen3::Eigen TBB::tbb lbfgspp Threads::Threads)
target_sources(hgpt_core PRIVATE common/atomic_file.cc common/input_limits.cc)

add_subdirectory(geometry)
add_subdirectory(mocap)
add_subdirectory(gp)
add_subdirectory(tracking)
add_subdirectory(eval)
