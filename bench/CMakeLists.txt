find_package(benchmark REQUIRED)

# Micro-benchmarks of the refraction kernel against the textbook double formula (same run).
add_executable(refraction_bench refraction_bench.cpp)
target_link_libraries(refraction_bench PRIVATE snell::core benchmark::benchmark snell_warnings)
target_include_directories(refraction_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# intersect_bench: ray-mesh intersection, Embree 3 (robust off/on) and CGAL's AABB_tree on the same
# icospheres and rays, printed as tables (issue 3, section 6); not a Google Benchmark. snell's BVH
# joins as one more engine (engine_factories() in intersect_bench.cpp). `--quick` is the CI smoke
# run (< 20 s). Skipped, with a message, when Embree or the geometry layer is missing, so that a
# build without libembree-dev still configures.
find_package(embree 3 CONFIG QUIET)
find_package(TBB CONFIG QUIET)
find_package(CGAL 5.3 CONFIG QUIET)   # 5.3: AABB_tree::first_intersection for rays
if(TARGET snell::geometry AND TARGET embree AND TARGET TBB::tbb AND TARGET CGAL::CGAL)
  # The engines and ray sets, shared by intersect_bench and the atlas's §2 (atlas_intersection.cpp).
  add_library(snell_intersect_engines STATIC intersect_baselines.cpp intersect_snell.cpp ray_sets.cpp
                                           triangle_methods.cpp)
  target_include_directories(snell_intersect_engines PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(snell_intersect_engines PUBLIC snell::core PRIVATE embree CGAL::CGAL snell_warnings)
  add_executable(intersect_bench intersect_bench.cpp)
  target_link_libraries(intersect_bench PRIVATE snell_intersect_engines snell::geometry TBB::tbb snell_warnings)
  # bvh_profile: snell's first_hit alone on one mesh, for perf (bvh_profile.cpp).
  add_executable(bvh_profile bvh_profile.cpp)
  target_link_libraries(bvh_profile PRIVATE snell_intersect_engines snell::geometry snell_warnings)
else()
  message(STATUS "intersect_bench skipped: needs snell::geometry, Embree 3 (libembree-dev), TBB and CGAL >= 5.3")
endif()

# A CTest smoke run of the comparison (k = 5, 1e5 rays): it checks robustness counts, not speed —
# snell's rows must read 0 misses, 0 duplicates, 0 wrong parity from both origins.
if(TARGET intersect_bench AND SNELL_BUILD_TESTS)
  set(zeros "\\| +0 +0 +0 \\| +0 +0 +0 \\| +0 +0 +0 \\| +0 +0 +0 \\|")
  add_test(NAME intersect_bench_quick COMMAND intersect_bench --quick)
  set_tests_properties(intersect_bench_quick PROPERTIES
    PASS_REGULAR_EXPRESSION "snell +centre +${zeros}.*snell +off-centre +${zeros}")
endif()

# trace_bench: the non-sequential tracer on the built-in scenes, 1 and 2 threads, and an analytic
# sphere against its meshes (docs/BENCHMARKS.md). Its --quick run is a CTest smoke test.
if(TARGET snell::geometry)
  add_executable(trace_bench trace_bench.cpp)
  target_link_libraries(trace_bench PRIVATE snell::geometry snell::core snell_warnings)
  if(SNELL_BUILD_TESTS)
    add_test(NAME trace_bench_quick COMMAND trace_bench --quick)
    set_tests_properties(trace_bench_quick PROPERTIES PASS_REGULAR_EXPRESSION "critical.*tolerance 1e-05")
  endif()
endif()

# lens_bench: sequential real-ray throughput through a Cooke triplet (bench/data/cooke_triplet.json)
# with 1 and 2 threads, against a textbook loop in the same run and batoid's figures stated in
# issue 5; then the singlet and the triplet as analytic solids and as meshes in the Tracer, RMS spot
# against spot() (docs/BENCHMARKS.md). Its --quick run is a CTest smoke test: it must trace, and
# the analytic solids must agree with the sequential trace.
if(TARGET snell::geometry)
  find_package(TBB CONFIG REQUIRED)
  if(NOT DEFINED SNELL_SHARED_DATA)
    set(SNELL_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data")
  endif()
  add_executable(lens_bench lens_bench.cpp)
  target_link_libraries(lens_bench PRIVATE snell::geometry snell::core TBB::tbb snell_warnings)
  target_compile_definitions(lens_bench PRIVATE SNELL_SHARED_DATA="${SNELL_SHARED_DATA}"
                                                SNELL_BENCH_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  if(TARGET snell::viz)  # --charts: issue 5 §5's PNG charts
    target_link_libraries(lens_bench PRIVATE snell::viz)
    target_compile_definitions(lens_bench PRIVATE SNELL_BENCH_HAVE_VIZ=1)
  else()
    target_compile_definitions(lens_bench PRIVATE SNELL_BENCH_HAVE_VIZ=0)
  endif()
  if(SNELL_BUILD_TESTS)
    add_test(NAME lens_bench_quick COMMAND lens_bench --quick)
    set_tests_properties(lens_bench_quick PROPERTIES
      PASS_REGULAR_EXPRESSION "bit-identical: yes.*agree to ~1e-12.*tolerance 1e-03 mm.*agree to ~1e-12.*tolerance 1e-03 mm")
  endif()
endif()

# design_bench: time to converge for the lens-design oracles (a)-(e) and the achromat run, one
# thread (docs/BENCHMARKS.md, "Lens design"). Its --quick run is a CTest smoke test: every case
# must converge to its criterion (speed is not checked: the machine is shared).
if(TARGET snell::design)
  add_executable(design_bench design_bench.cpp)
  target_link_libraries(design_bench PRIVATE snell::design snell::core snell_warnings)
  if(SNELL_BUILD_TESTS)
    add_test(NAME design_bench_quick COMMAND design_bench --quick)
    set_tests_properties(design_bench_quick PROPERTIES PASS_REGULAR_EXPRESSION "all converged: yes")
  endif()
endif()

# The speed-accuracy atlas (issue 7, bench/atlas/atlas.hpp): a static library of sections, run by
# `snell bench atlas [--quick] [--out DIR]` — linked into the snell command here (the apps are
# configured before bench/), which then defines SNELL_CLI_HAVE_ATLAS=1. Needs the charts of
# snell::viz and the reference oracle of ../shared/data.
if(TARGET snell::viz)
  find_package(nlohmann_json 3 REQUIRED)
  if(NOT DEFINED SNELL_SHARED_DATA)
    set(SNELL_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data")
  endif()
  add_library(snell_atlas STATIC atlas/atlas_main.cpp atlas/atlas_refraction.cpp
                                atlas/atlas_intersection.cpp atlas/atlas_meshes.cpp)
  target_include_directories(snell_atlas PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/atlas
                                         PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(snell_atlas PUBLIC snell::core PRIVATE snell::geometry snell::viz nlohmann_json::nlohmann_json snell_warnings)
  target_compile_definitions(snell_atlas PRIVATE SNELL_SHARED_DATA="${SNELL_SHARED_DATA}")
  # §2 (ray–triangle methods) needs the Embree/CGAL engines; without them it reports itself skipped.
  if(TARGET snell_intersect_engines)
    target_link_libraries(snell_atlas PRIVATE snell_intersect_engines snell::geometry gmpxx gmp)
    target_compile_definitions(snell_atlas PRIVATE SNELL_ATLAS_HAVE_ENGINES=1)
  else()
    target_compile_definitions(snell_atlas PRIVATE SNELL_ATLAS_HAVE_ENGINES=0)
  endif()
  if(TARGET snell)
    target_link_libraries(snell PRIVATE snell_atlas)
    target_compile_definitions(snell PRIVATE SNELL_CLI_HAVE_ATLAS=1)
  endif()
  # CTest: the quick run writes every file and the certified kernel passes its own checks (0 TIR
  # misclassifications, T within the documented 2^-53; the atlas exits 1 otherwise). PNGs are
  # expected when an X server is reachable (ctest under xvfb-run -a).
  if(TARGET snell AND SNELL_BUILD_TESTS)
    set(atlas_out ${CMAKE_CURRENT_BINARY_DIR}/atlas-quick)
    set(atlas_files)
    foreach(f ATLAS.md atlas/refraction.md atlas/refraction_kernels.csv atlas/refraction_failures.csv
              atlas/refraction_throughput_error.csv atlas/refraction_near_critical.csv
              atlas/refraction_distance_bins.csv)
      list(APPEND atlas_files ${atlas_out}/${f})
    endforeach()
    add_test(NAME snell_bench_atlas_quick
      COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=bench -DARG=atlas
              "-DOPTION=--quick;--out;${atlas_out}"
              -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/atlas-quick.out.txt -DEXPECT_RC=0
              "-DSTDOUT_REGEX=check ok: certified scalar: 0 TIR misclassifications, largest T error [0-9.e+-]+ x 2\\^-53 \\(bound 1\\).*check ok: certified batch: 0 TIR misclassifications.*check ok: certified batch bit-identical.*atlas: [0-9.]+ s, all checks passed"
              "-DEXPECT_FILES=${atlas_files}"
              "-DEXPECT_FILES_WITH_DISPLAY=${atlas_out}/atlas/refraction_throughput_error.png;${atlas_out}/atlas/refraction_near_critical.png"
              -P ${PROJECT_SOURCE_DIR}/tests/apps/run_snell.cmake)
    # 60 s on 2 free cores; 300 s leaves room for a loaded machine (it timed out at 120 s under load 8).
    set_tests_properties(snell_bench_atlas_quick PROPERTIES TIMEOUT 300 FIXTURES_SETUP atlas_quick)
    # The written table, read back: the certified rows of every class within the bound.
    add_test(NAME snell_bench_atlas_table
      COMMAND ${CMAKE_COMMAND} -DCSV=${atlas_out}/atlas/refraction_kernels.csv
              -P ${CMAKE_CURRENT_SOURCE_DIR}/atlas/check_refraction_csv.cmake)
    set_tests_properties(snell_bench_atlas_table PROPERTIES FIXTURES_REQUIRED atlas_quick
      PASS_REGULAR_EXPRESSION "13 classes: the certified kernel has 0 TIR misclassifications")
  endif()
else()
  message(STATUS "the atlas (snell bench atlas) skipped: needs snell::viz")
endif()
