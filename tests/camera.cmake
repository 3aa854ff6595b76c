# Camera localization: voxel-map rendering, the section V-B sensor model, real SUN3D frames.
texgrid_test(voxel_render_test voxel_render_test.cpp LIBS texgrid::render)
target_include_directories(voxel_render_test PRIVATE ${PROJECT_SOURCE_DIR})
texgrid_test(camera_model_test camera_model_test.cpp LIBS texgrid::camera_model texgrid::localize_eval opencv_imgcodecs opencv_photo)
texgrid_test(camera_real_test camera_real_test.cpp LIBS texgrid::camera_model texgrid::grid texgrid::register texgrid::formats_image opencv_imgcodecs)
texgrid_test(render_cli_test render_cli_test.cpp LIBS texgrid::grid texgrid::formats opencv_imgcodecs nlohmann_json::nlohmann_json fmt::fmt)
add_dependencies(render_cli_test texgrid)
texgrid_test(camera_floor_test camera_floor_test.cpp LIBS texgrid::camera_model texgrid::grid)
texgrid_test(camera_sim_test camera_sim_test.cpp LIBS texgrid::camera_model texgrid::sim texgrid::floor texgrid::grid)
# Surfaces inside voxels: the fitted planes against the simulated lab's true surfaces.
texgrid_test(camera_surfaces_lab_test camera_surfaces_lab_test.cpp LIBS texgrid::camera_model texgrid::sim texgrid::grid)
add_dependencies(camera_sim_test texgrid)  # runs texgrid calibrate-motion as a pipeline does
