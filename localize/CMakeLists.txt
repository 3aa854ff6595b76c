# texgrid::localize (the particle filter, motion models, a run over a log), the sensor-model
# libraries built on it (texgrid::laser_model, texgrid::camera_model, texgrid::floorline) and
# texgrid::localize_eval (errors, run quality, plots); texgrid::sensors makes a run's sensor model.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/core/CMakeLists.txt)
  add_subdirectory(core)
endif()
foreach(part laser eval camera floorline sensors)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
