find_package(nlohmann_json 3 REQUIRED)   # reads the JSON-lines oracle
# ceres/jet.h is header-only; the kernel tests use it to prove that Jets flow through refract.
find_package(Ceres REQUIRED CONFIG)
snell_add_test(refraction_test SOURCES refraction_test.cpp
  LIBS snell::core nlohmann_json::nlohmann_json Ceres::ceres)
snell_add_test(medium_test SOURCES medium_test.cpp LIBS snell::core Ceres::ceres)
# GMP: the exact rational t that intersect_test compares snell's t with.
snell_add_test(intersect_test SOURCES intersect_test.cpp LIBS snell::core gmpxx gmp)
snell_add_test(solid_test SOURCES solid_test.cpp LIBS snell::core)
snell_add_test(camera_test SOURCES camera_test.cpp LIBS snell::core)
if(SNELL_BUILD_GEOMETRY)  # uses geometry's mesh generators
  find_package(TBB REQUIRED)
  snell_add_test(mesh_robustness_test SOURCES mesh_robustness_test.cpp
    LIBS snell::core snell::geometry TBB::tbb)
  snell_add_test(trace_test SOURCES trace_test.cpp LIBS snell::core snell::geometry)
endif()
snell_add_test(sequential_test SOURCES sequential_test.cpp LIBS snell::core)
snell_add_test(lens_analysis_test SOURCES lens_analysis_test.cpp LIBS snell::core)
snell_add_test(beam_test SOURCES beam_test.cpp LIBS snell::core)
snell_add_test(mirror_test SOURCES mirror_test.cpp LIBS snell::core)
