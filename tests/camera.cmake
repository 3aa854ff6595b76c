# Camera localization (issue 8): voxel-map rendering, the section V-B sensor model, real SUN3D frames.
texgrid_test(voxel_render_test voxel_render_test.cpp LIBS texgrid::render)
target_include_directories(voxel_render_test PRIVATE ${PROJECT_SOURCE_DIR})
texgrid_test(camera_model_test camera_model_test.cpp LIBS texgrid::camera_model texgrid::localize opencv_imgcodecs)
