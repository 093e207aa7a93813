# Benchmarks of the hardware backends: codec, parser, kinematics, and the per-tick cost of the
# Falcon and SpaceMouse devices against in-process emulators (no USB on CI machines).
graspsim_add_bench(NAME bench_haptics_hw
  SOURCES bench_haptics_hw.cpp ${PROJECT_SOURCE_DIR}/tests/haptics/hw/falcon_emulator.cpp
  LIBS graspsim::haptics_hw)
target_include_directories(bench_haptics_hw PRIVATE ${GRASPSIM_INCLUDE_ROOT})
