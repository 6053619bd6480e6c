# libFuzzer targets for every parser of outside data (docs/RELIABILITY.md). SNELL_BUILD_FUZZ=ON
# (top-level CMakeLists.txt) instruments the whole build for coverage with ASan and UBSan;
# scripts/fuzz.sh configures, builds and runs them. Seed corpora: fuzz/corpus/<target>/.
set(snell_fuzz_flags -fsanitize=fuzzer)

function(snell_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_compile_options(${name} PRIVATE ${snell_fuzz_flags})
  target_link_options(${name} PRIVATE ${snell_fuzz_flags})
endfunction()

find_package(nlohmann_json 3 REQUIRED)
# The JSON-lines helpers are compiled in directly: no need to build the snell command.
snell_add_fuzzer(fuzz_jsonl SOURCES fuzz_jsonl.cpp ${PROJECT_SOURCE_DIR}/apps/snell/jsonl.cpp
  LIBS snell::core nlohmann_json::nlohmann_json)
target_include_directories(fuzz_jsonl PRIVATE ${PROJECT_SOURCE_DIR}/apps/snell)

if(SNELL_BUILD_GEOMETRY)
  foreach(t scene snell_lens lens_json zmx mesh_ply mesh_obj mesh_stl mesh_off)
    snell_add_fuzzer(fuzz_${t} SOURCES fuzz_${t}.cpp LIBS snell::geometry)
  endforeach()
endif()
