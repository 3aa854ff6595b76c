# texgrid::localize (particle filter, motion and laser models, eval, plots) and the sensor-model
# libraries built on it (texgrid::camera_model, texgrid::floorline).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/core/CMakeLists.txt)
  add_subdirectory(core)
endif()
foreach(part camera floorline)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
