# haptics benchmarks; the hardware backends' benchmarks are in hw/.
graspsim_add_bench(NAME bench_haptics SOURCES bench_clock.cpp bench_watchdog.cpp LIBS graspsim::haptics)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/hw/CMakeLists.txt)
  add_subdirectory(hw)
endif()
