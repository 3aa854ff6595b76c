# Point-cloud formats (PLY, PCD, XYZ/PTS), cloud operations, and real clouds checked against PCL.
texgrid_test(ply_test ply_test.cpp LIBS texgrid::formats)
texgrid_test(pcd_test pcd_test.cpp LIBS texgrid::formats)
