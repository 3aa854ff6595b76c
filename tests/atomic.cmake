texgrid_test(atomic_file_test atomic_file_test.cpp LIBS texgrid::formats)
