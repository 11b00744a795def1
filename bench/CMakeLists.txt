add_executable(dppo_bench learner_bench.cc)
target_link_libraries(dppo_bench PRIVATE dppo benchmark::benchmark)
target_precompile_headers(dppo_bench REUSE_FROM dppo)

# the runtime's act() (header-only, no LibTorch in its path, as on a robot), on a file the
# exporter writes
add_executable(runtime_bench runtime_bench.cc)
target_link_libraries(runtime_bench PRIVATE dppo)
target_precompile_headers(runtime_bench REUSE_FROM dppo)

# the locomotion env against raw MuJoCo on the same model and terrain
add_executable(locomotion_bench locomotion_bench.cc)
target_link_libraries(locomotion_bench PRIVATE dppo)
target_precompile_headers(locomotion_bench REUSE_FROM dppo)

# stairs as one height field (the task's choice) or as boxes
add_executable(terrain_geometry_bench terrain_geometry_bench.cc)
target_link_libraries(terrain_geometry_bench PRIVATE dppo)
target_precompile_headers(terrain_geometry_bench REUSE_FROM dppo)

# the collectives of data-parallel training between local processes (c10d Gloo on loopback)
add_executable(allreduce_bench allreduce_bench.cc)
target_link_libraries(allreduce_bench PRIVATE dppo)
target_precompile_headers(allreduce_bench REUSE_FROM dppo)

# MuJoCo's solver and contact settings (locomotion.physics.*): speed and effect on the motion
add_executable(physics_bench physics_bench.cc)
target_link_libraries(physics_bench PRIVATE dppo)
target_precompile_headers(physics_bench REUSE_FROM dppo)

# smoke runs at a tiny size, in the test suite: a bench that crashes or prints no figure fails
# (runtime_bench once aborted unseen on a format change)
if(BUILD_TESTING)
  add_test(NAME Bench.RuntimeBenchTimesEveryKernelItRuns COMMAND runtime_bench)
  set_tests_properties(Bench.RuntimeBenchTimesEveryKernelItRuns PROPERTIES
                       PASS_REGULAR_EXPRESSION "portable +median +[0-9.]+ us")
  # a file of another format version is refused with the runtime's own error, not a crash
  add_test(NAME Bench.RuntimeBenchRefusesAnotherFormatVersion
           COMMAND /bin/sh -c "printf 'DPPOPOL\\000\\143\\000\\000\\000' > planted_v99.bin && $<TARGET_FILE:runtime_bench> planted_v99.bin")
  set_tests_properties(Bench.RuntimeBenchRefusesAnotherFormatVersion PROPERTIES
                       PASS_REGULAR_EXPRESSION "error: planted_v99.bin: unsupported runtime policy version 99")
  add_test(NAME Bench.PhysicsBenchRunsTheReference
           COMMAND physics_bench --envs 4 --steps 2 --threads 1 --only reference)
  set_tests_properties(Bench.PhysicsBenchRunsTheReference PROPERTIES
                       PASS_REGULAR_EXPRESSION "reference +[0-9]+ +[0-9]+")
  add_test(NAME Bench.LocomotionBenchStepsTheEnvAndRawPhysics
           COMMAND locomotion_bench --envs 4 --steps 2 --variant flat)
  set_tests_properties(Bench.LocomotionBenchStepsTheEnvAndRawPhysics PROPERTIES
                       PASS_REGULAR_EXPRESSION "env policy steps/s: 1 thread [0-9]+, 2 threads [0-9]+")
  add_test(NAME Bench.TerrainGeometryBenchComparesHeightFieldAndBoxes
           COMMAND terrain_geometry_bench --robots 2 --steps 20 --levels 2)
  set_tests_properties(Bench.TerrainGeometryBenchComparesHeightFieldAndBoxes PROPERTIES
                       PASS_REGULAR_EXPRESSION "\\| x[0-9]+\\.[0-9]+")
  add_test(NAME Bench.AllreduceBenchTimesEveryCollective COMMAND allreduce_bench 2)
  set_tests_properties(Bench.AllreduceBenchTimesEveryCollective PROPERTIES
                       PASS_REGULAR_EXPRESSION "fingerprint \\+ check[^\n]*median +[0-9.]+ us")
  add_test(NAME Bench.LearnerBenchRunsAKernel
           COMMAND dppo_bench --benchmark_filter=BM_DistortedValue --benchmark_min_time=0.01)
  set_tests_properties(Bench.LearnerBenchRunsAKernel PROPERTIES
                       PASS_REGULAR_EXPRESSION "BM_DistortedValue +[0-9.]+ ms")
endif()
