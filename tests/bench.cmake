# hf_bench: its grid geometry and accuracy measure against Embree's triangle BVH, a --quick run whose
# JSON is checked for shape and sane accuracy (never for speed), and small command-line cases (dda16,
# the memory skip, --fbm sizes); the tracer target and the pbrt-v2 comparison, on the build's viewer_offline
# and stand-in scripts.
if(TARGET hfe_bench)
  find_package(nlohmann_json 3 REQUIRED)  # Debian nlohmann-json3-dev, for reading the JSON back
  hfe_add_test(test_bench_grid SOURCES test_bench_grid.cpp LIBS hfe_bench hfe_test_support embree)
  hfe_add_test(test_bench_targets SOURCES test_bench_targets.cpp LIBS hfe_bench)
  # One round of landsea-big at most: the tracer target's real runs take about 1.2 s each.
  hfe_add_test(test_bench_tracer SOURCES test_bench_tracer.cpp LIBS hfe_bench)
  target_compile_definitions(test_bench_tracer PRIVATE HFE_VIEWER_OFFLINE="$<TARGET_FILE:viewer_offline>")
  add_dependencies(test_bench_tracer viewer_offline)
  # hf_bench --pbrt's comparison: one real round pair on hftest (about 2 s), and stand-ins for pbrt-v2.
  hfe_add_test(test_bench_pbrt SOURCES test_bench_pbrt.cpp LIBS hfe_bench hfembree_render)
  target_compile_definitions(test_bench_pbrt PRIVATE HFE_VIEWER_OFFLINE="$<TARGET_FILE:viewer_offline>"
                                                     HFE_HF_TERRAIN="$<TARGET_FILE:hf_terrain>"
                                                     HFE_HF_BENCH="$<TARGET_FILE:hf_bench>")
  add_dependencies(test_bench_pbrt viewer_offline hf_terrain hf_bench)
  hfe_add_test(test_bench_quick SOURCES test_bench_quick.cpp LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(test_bench_quick PRIVATE HF_BENCH_EXE="$<TARGET_FILE:hf_bench>")
  add_dependencies(test_bench_quick hf_bench)
  hfe_add_test(test_bench_cli SOURCES test_bench_cli.cpp LIBS hfembree_io nlohmann_json::nlohmann_json)
  # --embree-peer's real case needs another build's hf_bench, on the other Embree (scripts/run-tests.sh).
  set(HFE_BENCH_PEER "" CACHE FILEPATH "An hf_bench built against the other Embree, for hf_bench --embree-peer's test")
  target_compile_definitions(test_bench_cli PRIVATE HF_BENCH_EXE="$<TARGET_FILE:hf_bench>"
                                                    HF_BENCH_PEER="${HFE_BENCH_PEER}")
  add_dependencies(test_bench_cli hf_bench)
endif()
