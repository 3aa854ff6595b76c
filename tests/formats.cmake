# Point-cloud formats (PLY, PCD, XYZ/PTS), cloud operations, and real clouds checked against PCL.
texgrid_test(ply_test ply_test.cpp LIBS texgrid::formats)
texgrid_test(pcd_test pcd_test.cpp LIBS texgrid::formats)
texgrid_test(xyz_test xyz_test.cpp LIBS texgrid::formats)
texgrid_test(cloud_ops_test cloud_ops_test.cpp LIBS texgrid::formats)
texgrid_test(cloud_io_test cloud_io_test.cpp LIBS texgrid::formats)
texgrid_test(real_clouds_test real_clouds_test.cpp LIBS texgrid::formats ${PCL_LIBRARIES})
target_include_directories(real_clouds_test PRIVATE ${PCL_INCLUDE_DIRS})
