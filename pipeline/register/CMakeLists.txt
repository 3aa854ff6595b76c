# texgrid::register: scans aligned into one frame (pairwise GICP/NDT/ICP, pose graph, targets),
# and RGB-D frames turned into colored scans. PCL is included only by the pcl_*.cpp files; GICP and
# point-to-plane ICP are our own Gauss-Newton (gicp.cpp), NDT is PCL's.
add_library(texgrid_register
  cloud_metrics.cpp
  degeneracy.cpp
  gicp.cpp
  level_frame.cpp
  global_refinement.cpp
  multi_scan.cpp
  pair_align.cpp
  pair_tasks.cpp
  pcl_align.cpp
  pcl_preprocess.cpp
  pose_graph.cpp
  preprocess.cpp
  color_agreement.cpp
  colored_icp.cpp
  pose_prior.cpp
  robust_pose_graph.cpp
  rgbd_ingest.cpp
  target_align.cpp
  # registration without initial poses: features, robust estimate, which scans overlap
  global/colored_refinement.cpp
  global/global_align.cpp
  global/image_features.cpp
  global/pair_graph.cpp
  global/pcl_features.cpp
  global/robust_estimate.cpp
  global/scan_context.cpp
  global/unposed_registration.cpp
  trust_region.cpp
)
add_library(texgrid::register ALIAS texgrid_register)
target_include_directories(texgrid_register PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(texgrid_register SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(texgrid_register PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(texgrid_register
  PUBLIC texgrid::formats Eigen3::Eigen
  PRIVATE ${PCL_LIBRARIES} opencv_core opencv_imgproc opencv_features2d TBB::tbb spdlog::spdlog fmt::fmt)
texgrid_warnings(texgrid_register)
# PCL's inlined Eigen code trips GCC 12's flow warnings; they are not ours.
set_source_files_properties(pcl_align.cpp pcl_preprocess.cpp global/pcl_features.cpp PROPERTIES
  COMPILE_OPTIONS "-Wno-maybe-uninitialized;-Wno-array-bounds;-Wno-stringop-overflow")
