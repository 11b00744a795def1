add_executable(dppo_bench learner_bench.cc)
target_link_libraries(dppo_bench PRIVATE dppo benchmark::benchmark)
target_precompile_headers(dppo_bench REUSE_FROM dppo)
