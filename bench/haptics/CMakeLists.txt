# haptics benchmarks; the hardware backends' benchmarks are in hw/.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/hw/CMakeLists.txt)
  add_subdirectory(hw)
endif()
