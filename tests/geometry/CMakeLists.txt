snell_add_test(icosphere_test SOURCES icosphere_test.cpp LIBS snell::geometry)
snell_add_test(mesh_check_test SOURCES mesh_check_test.cpp LIBS snell::geometry)
snell_add_test(mesh_io_test SOURCES mesh_io_test.cpp LIBS snell::geometry)
# The committed sample meshes (written by data/make_samples.py).
target_compile_definitions(mesh_io_test PRIVATE
  SNELL_GEOMETRY_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
snell_add_test(mesh_repair_test SOURCES mesh_repair_test.cpp LIBS snell::geometry)
snell_add_test(box_test SOURCES box_test.cpp LIBS snell::geometry)
snell_add_test(cylinder_test SOURCES cylinder_test.cpp LIBS snell::geometry)
snell_add_test(bumpy_sphere_test SOURCES bumpy_sphere_test.cpp LIBS snell::geometry)
snell_add_test(thin_shell_test SOURCES thin_shell_test.cpp LIBS snell::geometry)
find_package(nlohmann_json 3 REQUIRED)
# Needs ../shared/data/lenses/singlet_nbk7_f100.json and its .reference.json.
snell_add_test(lens_file_test SOURCES lens_file_test.cpp LIBS snell::geometry nlohmann_json::nlohmann_json)
snell_add_test(tessellate_test SOURCES tessellate_test.cpp LIBS snell::geometry)
snell_add_test(shading_normals_test SOURCES shading_normals_test.cpp LIBS snell::geometry)
snell_add_test(prism_tumbler_test SOURCES prism_tumbler_test.cpp LIBS snell::geometry)
snell_add_test(scene_file_test SOURCES scene_file_test.cpp LIBS snell::geometry)
# Zemax .zmx files: the hand-written ones in data/, checked against ../shared/data/lenses/; the
# writer's round trips (the .zmx files in data/, the Cooke triplet of bench/data).
snell_add_test(zmx_file_test SOURCES zmx_file_test.cpp LIBS snell::geometry nlohmann_json::nlohmann_json)
target_compile_definitions(zmx_file_test PRIVATE SNELL_ZMX_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SNELL_BENCH_DATA="${PROJECT_SOURCE_DIR}/bench/data")
# snell's own .lens format: the hand-typed singlet in data/, round trips through the writer (the
# Cooke triplet of bench/data, the .zmx files in data/), and the error messages.
snell_add_test(snell_lens_file_test SOURCES snell_lens_file_test.cpp LIBS snell::geometry nlohmann_json::nlohmann_json)
target_compile_definitions(snell_lens_file_test PRIVATE SNELL_LENS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SNELL_BENCH_DATA="${PROJECT_SOURCE_DIR}/bench/data")
# The bad-input catalogue of issue 8 §3 (docs/RELIABILITY.md): every reader, one row per bad file.
snell_add_test(bad_input_test SOURCES bad_input_test.cpp LIBS snell::geometry)
target_compile_definitions(bad_input_test PRIVATE SNELL_GEOMETRY_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
# Mirrors in the three lens forms: data/cassegrain_f10.{lens,zmx,json}, round trips, errors.
snell_add_test(mirror_lens_file_test SOURCES mirror_lens_file_test.cpp LIBS snell::geometry)
target_compile_definitions(mirror_lens_file_test PRIVATE SNELL_MIRROR_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
