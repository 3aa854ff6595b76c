texgrid_test(report_test report_test.cpp LIBS texgrid::report opencv_core opencv_imgproc opencv_imgcodecs)
target_compile_definitions(report_test PRIVATE TEXGRID_VENDOR_DIR="${TEXGRID_VENDOR_DIR}")
texgrid_test(report_fig3_test report_fig3_test.cpp LIBS texgrid::report opencv_core opencv_imgcodecs)
