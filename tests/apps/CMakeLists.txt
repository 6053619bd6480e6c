# Tests of the snell command: the JSON-lines helpers directly (Google Test), and the built
# executable end to end (run_snell.cmake drives it; jsonl_check compares its output).
find_package(nlohmann_json 3 REQUIRED)  # jsonl_check reads JSON with it

snell_add_test(jsonl_test SOURCES jsonl_test.cpp LIBS snell_cli_jsonl)

add_executable(jsonl_check jsonl_check.cpp)
target_link_libraries(jsonl_check PRIVATE snell_cli_jsonl nlohmann_json::nlohmann_json snell_warnings)

set(run_snell ${CMAKE_CURRENT_SOURCE_DIR}/run_snell.cmake)
# A bad input file leaves the outputs a command was asked to write untouched (issue 8 §3).
set(untouched_output ${CMAKE_CURRENT_SOURCE_DIR}/untouched_output.cmake)
set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(out ${CMAKE_CURRENT_BINARY_DIR})

# Good lines, a TIR line, an exactly critical line, a tangent line and bad lines: the bad ones are
# answered by error lines in place, the good ones after them still answered, exit status 1.
add_test(NAME snell_refract_small
  COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=refract
          -DINPUT=${data}/refract_small.jsonl -DOUTPUT=${out}/refract_small.out.jsonl
          -DEXPECT_RC=1 "-DSTDERR_REGEX=line 6: invalid JSON"
          -DCHECKER=$<TARGET_FILE:jsonl_check> -DCHECK_MODE=compare
          -DREFERENCE=${data}/refract_small.expected.jsonl
          -P ${run_snell})

# --decimal writes JSON numbers: 0.25 is exact, so it prints as such.
add_test(NAME snell_refract_decimal
  COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=refract -DOPTION=--decimal
          -DINPUT=${data}/refract_small.jsonl -DOUTPUT=${out}/refract_decimal.out.jsonl
          -DEXPECT_RC=1 "-DSTDOUT_REGEX=^{\"tir\": false, \"t\": \\[0, 0, -1\\], \"cos_t\": 1, \"Rs\": 0.25,"
          -P ${run_snell})

# A NaN, infinite or zero-length direction in a batch is answered by an error line in its place;
# the other answers are byte-identical to those of the batch without it (issue 8 §4).
add_test(NAME snell_refract_bad_rays_disturb_no_other
  COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=refract
          -DINPUT=${data}/refract_isolation.jsonl -DOUTPUT=${out}/refract_isolation "-DBAD_LINES=3;5;7"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/batch_isolation.cmake)

# The first 2,000 oracle cases: the TIR decision agrees on every line; the oracle's extra fields
# ("kind", "tir", "t", ...) are ignored by snell refract, so every line is answered (status 0).
add_test(NAME snell_refract_oracle_tir
  COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=refract
          -DINPUT=${SNELL_SHARED_DATA}/refraction/oracle.jsonl -DHEAD=2000
          -DOUTPUT=${out}/refract_oracle.out.jsonl -DEXPECT_RC=0
          -DCHECKER=$<TARGET_FILE:jsonl_check> -DCHECK_MODE=tir
          -DREFERENCE=${SNELL_SHARED_DATA}/refraction/oracle.jsonl -DCOUNT=2000
          -P ${run_snell})

add_test(NAME snell_materials
  COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=materials
          -DOUTPUT=${out}/materials.out.txt -DEXPECT_RC=0 -DSTDOUT_REGEX=critical
          -P ${run_snell})

# The main job: every built-in scene traced and written (PNGs when an X server is reachable:
# ctest runs under xvfb-run -a). The pictures themselves are checked by tests/viz.
if(TARGET snell::viz)
  set(demo_out ${out}/demo-out)
  set(demo_files)
  set(demo_pngs)
  foreach(scene straw coin fibre prism critical)
    list(APPEND demo_files ${demo_out}/${scene}.vtm ${demo_out}/${scene}_rays.vtp)
    list(APPEND demo_pngs ${demo_out}/${scene}.png)
  endforeach()
  # What the built-in scenes' cameras see: written without a display.
  list(APPEND demo_files ${demo_out}/straw_waterline.png ${demo_out}/straw_side.png
                         ${demo_out}/straw_eye.png ${demo_out}/coin_eye.png)
  add_test(NAME snell_demo
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=demo "-DOPTION=--out;${demo_out}"
            -DOUTPUT=${out}/demo.out.txt -DEXPECT_RC=0
            "-DSTDOUT_REGEX=coin +[0-9]+ rays +[0-9]+ segments.*prism +[0-9]+ rays.*straw +[0-9]+ rays"
            "-DEXPECT_FILES=${demo_files}" "-DEXPECT_FILES_WITH_DISPLAY=${demo_pngs}"
            -P ${run_snell})
  add_test(NAME snell_trace_builtin
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=trace -DARG=prism
            "-DOPTION=--vtp;${out}/trace_prism.vtp;--vtm;${out}/trace_prism.vtm;--png;${out}/trace_prism.png;--view;perspective"
            -DOUTPUT=${out}/trace_prism.out.txt -DEXPECT_RC=0 -DEXPECT_RC_WITHOUT_DISPLAY=1
            "-DSTDOUT_REGEX=prism +[0-9]+ rays"
            "-DEXPECT_FILES=${out}/trace_prism.vtp;${out}/trace_prism.vtm"
            "-DEXPECT_FILES_WITH_DISPLAY=${out}/trace_prism.png"
            -P ${run_snell})
  add_test(NAME snell_trace_camera_png
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=trace -DARG=coin
            "-DOPTION=--camera-png;${out}/trace_coin_camera.png"
            -DOUTPUT=${out}/trace_coin_camera.out.txt -DEXPECT_RC=0 "-DSTDOUT_REGEX=camera 'eye': 480x360 pixels"
            "-DEXPECT_FILES=${out}/trace_coin_camera.png" -P ${run_snell})
  add_test(NAME snell_trace_camera_png_no_camera
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=trace -DARG=prism
            "-DOPTION=--camera-png;${out}/trace_prism_camera.png"
            -DOUTPUT=${out}/trace_prism_camera.out.txt -DEXPECT_RC=2
            "-DSTDERR_REGEX=prism: --camera-png: the scene has no camera" -P ${run_snell})
  # A bad scene file (unknown material): exit status non-zero, the existing outputs untouched.
  # (Not run in a build without viz.)
  add_test(NAME snell_trace_bad_file_leaves_output
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=trace -DARG=${data}/bad_unknown_material.json
            "-DOPTION=--png;${out}/untouched/existing.png;--vtp;${out}/untouched/existing.vtp"
            "-DEXISTING=${out}/untouched/existing.png;${out}/untouched/existing.vtp"
            -DOUTPUT=${out}/trace_bad_file.txt "-DSTDERR_REGEX=bad_unknown_material.json:1: .*unknown material 'unobtainium'"
            -P ${untouched_output})
  add_test(NAME snell_trace_missing_scene
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=trace -DARG=${data}/no_such_scene.json
            -DOUTPUT=${out}/trace_missing.out.txt -DEXPECT_RC=2
            "-DSTDERR_REGEX=no_such_scene.json: no such file, and no built-in scene.*straw" -P ${run_snell})
  add_test(NAME snell_trace_bad_option
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=trace -DARG=prism
            "-DOPTION=--color;sepia" -DOUTPUT=${out}/trace_bad_option.out.txt -DEXPECT_RC=2
            "-DSTDERR_REGEX=--color: expected wavelength, weight or depth, got 'sepia'" -P ${run_snell})
  add_test(NAME snell_trace_bad_depth
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=trace -DARG=prism
            "-DOPTION=--max-depth;-3" -DOUTPUT=${out}/trace_bad_depth.out.txt -DEXPECT_RC=2
            "-DSTDERR_REGEX=max_depth" -P ${run_snell})
endif()

add_test(NAME snell_unknown_command
  COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=bogus
          -DOUTPUT=${out}/bogus.out.txt -DEXPECT_RC=2 "-DSTDERR_REGEX=unknown command 'bogus'"
          -P ${run_snell})

add_test(NAME snell_unknown_option
  COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=refract -DOPTION=--bogus
          -DOUTPUT=${out}/bogus_option.out.txt -DEXPECT_RC=2 -P ${run_snell})

add_test(NAME snell_version
  COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=--version
          -DOUTPUT=${out}/version.out.txt -DEXPECT_RC=0
          "-DSTDOUT_REGEX=^snell ${PROJECT_VERSION}\n$" -P ${run_snell})

add_test(NAME snell_help
  COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=help
          -DOUTPUT=${out}/help.out.txt -DEXPECT_RC=0 "-DSTDOUT_REGEX=refract.*demo.*trace.*view.*materials"
          -P ${run_snell})

# snell intersect, on a hand-written closed octahedron (data/octahedron.off: vertices ±e_x, ±e_y,
# ±e_z, faces 0..7 in the octants (+,+,+) (-,+,+) (-,-,+) (+,-,+) (+,+,-) (-,+,-) (-,-,-)
# (+,-,-), outward oriented). data/intersect_small.jsonl has rays from inside through a face,
# exactly through a vertex and exactly through an edge (one crossing each), the same from outside
# (two crossings with --all), misses, t_min / t_max windows (the interval is (t_min, t_max]),
# and bad lines. The expected files give the correctly rounded t and p; where a ray goes exactly
# through a vertex or an edge, "face" lists the faces that meet there (the perturbation picks
# exactly one of them, the test does not pin which).
if(TARGET snell::geometry)
  set(octahedron ${data}/octahedron.off)

  add_test(NAME snell_intersect_first
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=intersect -DARG=${octahedron}
            -DINPUT=${data}/intersect_small.jsonl -DOUTPUT=${out}/intersect_first.out.jsonl
            -DEXPECT_RC=1 "-DSTDERR_REGEX=line 14: Bvh::first_hit: ray direction is the zero vector.*8 of 23 lines rejected"
            -DCHECKER=$<TARGET_FILE:jsonl_check> -DCHECK_MODE=compare
            -DREFERENCE=${data}/intersect_small.expected.jsonl
            -P ${run_snell})

  add_test(NAME snell_intersect_bad_rays_disturb_no_other
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=intersect -DARG=${octahedron}
            -DINPUT=${data}/intersect_isolation.jsonl -DOUTPUT=${out}/intersect_isolation "-DBAD_LINES=3;5;7"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/batch_isolation.cmake)
  add_test(NAME snell_intersect_batches_agree_with_all
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DMESH=${octahedron}
            -DOUTPUT=${out}/intersect_batches -P ${CMAKE_CURRENT_SOURCE_DIR}/intersect_batches.cmake)
  add_test(NAME snell_intersect_all
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=intersect -DARG=${octahedron}
            -DOPTION=--all
            -DINPUT=${data}/intersect_small.jsonl -DOUTPUT=${out}/intersect_all.out.jsonl
            -DEXPECT_RC=1 "-DSTDERR_REGEX=line 14: Bvh::all_crossings: ray direction is the zero vector"
            -DCHECKER=$<TARGET_FILE:jsonl_check> -DCHECK_MODE=compare
            -DREFERENCE=${data}/intersect_all.expected.jsonl
            -P ${run_snell})

  # --decimal: 1/3 prints with 17 digits, the exact hit of line 6 as short numbers.
  add_test(NAME snell_intersect_decimal
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=intersect -DARG=${octahedron}
            -DOPTION=--decimal
            -DINPUT=${data}/intersect_small.jsonl -DOUTPUT=${out}/intersect_decimal.out.jsonl
            -DEXPECT_RC=1
            "-DSTDOUT_REGEX=^{\"face\": 0, \"t\": 0.33333333333333331, \"t_error\": [-+.e0-9]+, \"p\": \\[0.333333333333333[0-9]+, .*\n{\"face\": 0, \"t\": 1.5, \"t_error\": [-+.e0-9]+, \"p\": \\[0.25, 0.25, 0.5\\], \"entering\": true}\n"
            -P ${run_snell})

  # The first 12 lines are all good: status 0.
  add_test(NAME snell_intersect_clean
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=intersect -DARG=${octahedron}
            -DINPUT=${data}/intersect_small.jsonl -DHEAD=12 -DCHECKER=$<TARGET_FILE:jsonl_check>
            -DOUTPUT=${out}/intersect_clean.out.jsonl -DEXPECT_RC=0
            -P ${run_snell})

  # A mesh that cannot be read ends the command before any ray: status 2, the file named.
  add_test(NAME snell_intersect_missing_mesh
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=intersect
            -DARG=${data}/no_such_mesh.off -DINPUT=${data}/intersect_small.jsonl
            -DOUTPUT=${out}/intersect_missing.out.txt -DEXPECT_RC=2
            "-DSTDERR_REGEX=^snell intersect: [^\n]*no_such_mesh.off" -DSTDOUT_REGEX=^$
            -P ${run_snell})
  add_test(NAME snell_intersect_bad_mesh
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=intersect
            -DARG=${data}/broken.off -DINPUT=${data}/intersect_small.jsonl
            -DOUTPUT=${out}/intersect_broken.out.txt -DEXPECT_RC=2
            "-DSTDERR_REGEX=^snell intersect: [^\n]*broken.off" -DSTDOUT_REGEX=^$
            -P ${run_snell})

  add_test(NAME snell_intersect_no_mesh
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=intersect
            -DOUTPUT=${out}/intersect_no_mesh.out.txt -DEXPECT_RC=2
            "-DSTDERR_REGEX=no mesh file given" -P ${run_snell})
  add_test(NAME snell_intersect_unknown_option
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=intersect -DARG=${octahedron}
            -DOPTION=--bogus -DOUTPUT=${out}/intersect_bogus.out.txt -DEXPECT_RC=2
            "-DSTDERR_REGEX=unknown option '--bogus'" -P ${run_snell})
  add_test(NAME snell_intersect_help
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=help -DARG=intersect
            -DOUTPUT=${out}/intersect_help.out.txt -DEXPECT_RC=0
            "-DSTDOUT_REGEX=^usage: snell intersect MESH" -P ${run_snell})
endif()

# snell lens on the shared singlet (needs ../shared/data/lenses/singlet_nbk7_f100.json): the JSON
# figures agree with the reference's EFL to 12 digits (the test of the numbers themselves is
# tests/geometry/lens_file_test.cpp); the same from the .zmx copy; the table prints; a missing file
# exits 2 naming it.
if(SNELL_BUILD_GEOMETRY)
  set(singlet ${SNELL_SHARED_DATA}/lenses/singlet_nbk7_f100.json)
  add_test(NAME snell_lens_json
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=lens -DARG=${singlet} -DOPTION=--json
            -DOUTPUT=${out}/lens.json -DEXPECT_RC=0
            "-DSTDOUT_REGEX=\"efl_mm\":99\\.668130346775[0-9]*,.*\"rays\":1261"
            -P ${run_snell})
  # The same singlet as a hand-written Zemax file (tests/geometry/data; zmx_file_test checks it).
  add_test(NAME snell_lens_zmx_json
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=lens
            -DARG=${CMAKE_CURRENT_SOURCE_DIR}/../geometry/data/singlet_nbk7_f100.zmx -DOPTION=--json
            -DOUTPUT=${out}/lens_zmx.json -DEXPECT_RC=0
            "-DSTDOUT_REGEX=\"efl_mm\":99\\.668130346775[0-9]*,.*\"rays\":1261.*\"name\":\"singlet_nbk7_f100\""
            -P ${run_snell})
  add_test(NAME snell_lens_table
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=lens -DARG=${singlet}
            -DOUTPUT=${out}/lens.txt -DEXPECT_RC=0 "-DSTDOUT_REGEX=EFL 99\\.6681303468 mm"
            -P ${run_snell})
  # The same singlet typed by hand in snell's .lens format (tests/geometry/data;
  # snell_lens_file_test checks it); --write-lens converts the JSON and the .zmx to the format, and
  # the converted JSON reads back with the same EFL.
  set(lens_data ${CMAKE_CURRENT_SOURCE_DIR}/../geometry/data)
  add_test(NAME snell_lens_lens_json
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=lens
            -DARG=${lens_data}/singlet_nbk7_f100.lens -DOPTION=--json
            -DOUTPUT=${out}/lens_lens.json -DEXPECT_RC=0
            "-DSTDOUT_REGEX=\"efl_mm\":99\\.668130346775[0-9]*,.*\"rays\":1261.*\"name\":\"singlet_nbk7_f100\""
            -P ${run_snell})
  # A finite object with object heights, three wavelengths and the stop behind the lens, aimed:
  # the JSON says so and carries the polychromatic figures (the numbers: tests/core/beam_test.cpp).
  add_test(NAME snell_lens_finite_object_aimed
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=lens
            -DARG=${CMAKE_CURRENT_SOURCE_DIR}/data/singlet_finite_object.lens "-DOPTION=--aim;--json"
            -DOUTPUT=${out}/lens_finite.json -DEXPECT_RC=0
            "-DSTDOUT_REGEX=\"object_height_mm\":20\\.0,\"polychromatic\".*\"object_distance_mm\":300\\.0.*\"ray_aiming\":true"
            -P ${run_snell})
  # A Cassegrain telescope (tests/geometry/data; mirror_lens_file_test checks it): two mirrors, the
  # closed-form f = 1000 mm with the image 100 mm behind the primary, a perfect axial image.
  add_test(NAME snell_lens_mirror_cassegrain
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=lens
            -DARG=${lens_data}/cassegrain_f10.lens -DOUTPUT=${out}/lens_cassegrain.txt -DEXPECT_RC=0
            "-DSTDOUT_REGEX=1 +-400 +-1 +-150  mirror .*EFL 1000 mm   BFL 250 mm   paraxial focus at z = 100 mm.*\n  0 deg +[0-9]+ .* 0\\.0000000000  0\\.0000000000\n"
            -P ${run_snell})
  add_test(NAME snell_lens_write_lens
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=lens -DARG=${singlet}
            "-DOPTION=--write-lens;${out}/singlet_from_json.lens" -DOUTPUT=${out}/lens_write_lens.txt
            -DEXPECT_RC=0 "-DEXPECT_FILES=${out}/singlet_from_json.lens" -P ${run_snell})
  set_tests_properties(snell_lens_write_lens PROPERTIES FIXTURES_SETUP snell_lens_written)
  add_test(NAME snell_lens_written_json
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=lens
            -DARG=${out}/singlet_from_json.lens -DOPTION=--json -DOUTPUT=${out}/lens_written.json -DEXPECT_RC=0
            "-DSTDOUT_REGEX=\"efl_mm\":99\\.668130346775[0-9]*,.*\"rays\":1261"
            -P ${run_snell})
  set_tests_properties(snell_lens_written_json PROPERTIES FIXTURES_REQUIRED snell_lens_written)
  add_test(NAME snell_lens_write_lens_zmx
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=lens -DARG=${lens_data}/singlet_nbk7_f100.zmx
            "-DOPTION=--write-lens;${out}/singlet_from_zmx.lens;--json" -DOUTPUT=${out}/lens_write_lens_zmx.json
            -DEXPECT_RC=0 "-DEXPECT_FILES=${out}/singlet_from_zmx.lens"
            "-DSTDOUT_REGEX=\"efl_mm\":99\\.668130346775[0-9]*," -P ${run_snell})
  add_test(NAME snell_lens_write_lens_unwritable
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=lens -DARG=${singlet}
            "-DOPTION=--write-lens;${out}/no_such_dir/singlet.lens" -DOUTPUT=${out}/lens_write_lens_unwritable.txt
            -DEXPECT_RC=1 "-DSTDERR_REGEX=no_such_dir/singlet.lens: cannot write" -P ${run_snell})
  # A bad lens file: exit status non-zero, the existing --write-lens target byte-identical.
  add_test(NAME snell_lens_bad_file_leaves_output
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=lens -DARG=${data}/bad_negative_thickness.lens
            "-DOPTION=--write-lens;${out}/untouched/existing.lens" "-DEXISTING=${out}/untouched/existing.lens"
            -DOUTPUT=${out}/lens_bad_file.txt
            "-DSTDERR_REGEX=bad_negative_thickness.lens:9: surface 1: thickness -3.6 inside 'N-BK7' is not positive"
            -P ${untouched_output})
  add_test(NAME snell_lens_lens_error
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=lens -DARG=${out}/no_such_lens.lens
            -DOUTPUT=${out}/lens_lens_error.txt -DEXPECT_RC=2 "-DSTDERR_REGEX=no_such_lens.lens: cannot read" -P ${run_snell})
  # The figures of issue 5 §6 beside the old ones: FFL, principal planes, Petzval sum, pupils,
  # and per field best focus and RMS wavefront error.
  add_test(NAME snell_lens_json_figures
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=lens -DARG=${singlet} -DOPTION=--json
            -DOUTPUT=${out}/lens_figures.json -DEXPECT_RC=0
            "-DSTDOUT_REGEX=\"entrance_pupil\":\\{\"diameter_mm\":10\\.0,\"z_mm\":0\\.0\\},\"exit_pupil\":.*\"ffl_mm\":98\\.47427128629[0-9]*,.*\"best_focus_z_mm\":101\\.79[0-9]*,.*\"wavefront_rms_waves\":0\\.1[0-9]*.*\"petzval_sum_per_mm\":0\\.00665[0-9]*,.*\"z_front_principal_mm\":1\\.19[0-9]*,.*\"z_rear_principal_mm\":2\\.40[0-9]*"
            -P ${run_snell})
  add_test(NAME snell_lens_table_figures
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=lens -DARG=${singlet}
            -DOUTPUT=${out}/lens_figures.txt -DEXPECT_RC=0
            "-DSTDOUT_REGEX=FFL 98\\.4742712863 mm.*Petzval sum 0\\.00665[0-9]* /mm.*entrance pupil at z = 0 mm, diameter 10 mm.*RMS wavefront waves"
            -P ${run_snell})
  if(TARGET snell::viz)
    # Spot diagrams are drawn without rendering: a PNG with or without a display.
    add_test(NAME snell_lens_spot
      COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=lens -DARG=${singlet}
              "-DOPTION=--spot;${out}/lens_spot.png" -DOUTPUT=${out}/lens_spot.txt -DEXPECT_RC=0
              "-DEXPECT_FILES=${out}/lens_spot.png" -P ${run_snell})
    # The layout is rendered: a PNG with a display (xvfb-run -a), status 1 and a message without.
    add_test(NAME snell_lens_layout
      COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=lens
              -DARG=${CMAKE_SOURCE_DIR}/bench/data/cooke_triplet.json
              "-DOPTION=--layout;${out}/lens_layout.png;--spot;${out}/lens_layout_spot.png"
              -DOUTPUT=${out}/lens_layout.txt -DEXPECT_RC=0 -DEXPECT_RC_WITHOUT_DISPLAY=1
              "-DEXPECT_FILES_WITH_DISPLAY=${out}/lens_layout.png;${out}/lens_layout_spot.png"
              -P ${run_snell})
    add_test(NAME snell_lens_spot_unwritable
      COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=lens -DARG=${singlet}
              "-DOPTION=--spot;${out}/no_such_dir/spot.png" -DOUTPUT=${out}/lens_spot_unwritable.txt
              -DEXPECT_RC=1 "-DSTDERR_REGEX=write_spot_diagram_png: cannot write" -P ${run_snell})
  endif()
  add_test(NAME snell_lens_spot_no_value
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=lens -DARG=${singlet} -DOPTION=--spot
            -DOUTPUT=${out}/lens_spot_no_value.txt -DEXPECT_RC=2 "-DSTDERR_REGEX=--spot needs a file name"
            -P ${run_snell})
  add_test(NAME snell_lens_missing_file
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=lens -DARG=${data}/no_such_lens.json
            -DOUTPUT=${out}/lens_missing.txt -DEXPECT_RC=2 "-DSTDERR_REGEX=no_such_lens.json: cannot read"
            -P ${run_snell})
endif()

# snell design (needs snell::design): oracle (b) of docs/DESIGN.md, a plano-convex lens in n = 1.5
# whose back conic recovers K = -n^2 = -2.25 to ~1e-14 with the RMS spot at the rounding floor;
# the table says the same; --out writes the .lens and the .zmx, which snell lens reads back with a
# spot at the rounding floor on the paraxial image plane; --spot (and --layout with a display)
# writes before and after pictures; one iteration is not convergence (status 1); the Cooke
# triplet's N-LAK9, not in the catalogue, cannot be named in a .zmx (status 1, the .lens is still
# written); bad --vary specs and hinge specs exit 2 naming the argument; a design file. The oracle
# is on axis (--field 0): by default the merit takes every field of the file, here 0 and 2 deg.
if(SNELL_BUILD_GEOMETRY AND TARGET snell::design)
  set(oracle_b ${data}/plano_convex_oracle_b.lens)
  add_test(NAME snell_design_oracle_b_json
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design -DARG=${oracle_b}
            "-DOPTION=--vary;2:conic;--field;0;--json" -DOUTPUT=${out}/design_oracle_b.json -DEXPECT_RC=0
            "-DSTDOUT_REGEX=\"fields\":\\[\\{\"angle_deg\":0\\.0,\"rays_after\":1261,.*\"rms_radius_chief_mm_after\":[0-9.]+e-1[0-9],.*\"final_rms_mm\":[0-9.]+e-1[0-9],.*\"merit\":\\{\"arms\":6,.*\"z_image_mm\":10[34]\\.[0-9]*\\}.*\"surfaces\":\\[\\{\"aspheric\":\\[\\],\"conic\":0\\.0,.*\\{\"aspheric\":\\[\\],\"conic\":-2\\.2(50000000000|49999999999)[0-9]*,.*\"termination\":\"convergence\".*\"variables\":\\[\\{\"after\":-2\\.2(50000000000|49999999999)[0-9]*,\"before\":0\\.0,"
            "-DSTDERR_REGEX=lens design: CONVERGENCE" -P ${run_snell})
  add_test(NAME snell_design_oracle_b_table
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design -DARG=${oracle_b}
            "-DOPTION=--vary;2:conic:-3:0;--efl;100;--field;0" -DOUTPUT=${out}/design_oracle_b.txt -DEXPECT_RC=0
            "-DSTDOUT_REGEX=2:conic \\[-3, 0\\] +0 +-2\\.2(50000000000|49999999999)[0-9]*\n.*RMS spot radius mm +[0-9.]+e-0[0-9] +[0-9.]+e-1[0-9]\n +EFL mm +100 +100\n.*\n  0 deg +[0-9.]+e-01 +[0-9.]+e-1[0-9] .*convergence after"
            -P ${run_snell})
  # Oracle (e) from the command line: a spherical mirror (data/spherical_mirror_f5.lens) bent into
  # the paraboloid with its focus on z = -100 (R = -200, conic -1 to ~1e-13, RMS at the rounding
  # floor); the result is written and snell lens reads it back as a perfect mirror.
  add_test(NAME snell_design_mirror_paraboloid
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design -DARG=${data}/spherical_mirror_f5.lens
            "-DOPTION=--vary;1:curvature;--vary;1:conic;--image-z;-100;--json;--out;${out}/mirror_paraboloid"
            -DOUTPUT=${out}/design_mirror.json -DEXPECT_RC=0
            "-DSTDOUT_REGEX=\"efl_after_mm\":(100\\.0|99\\.9999999999)[0-9]*,.*\"final_rms_mm\":[0-9.]+e-1[0-9],.*\"surfaces\":\\[\\{\"aspheric\":\\[\\],\"conic\":-(0\\.99999999999|1\\.00000000000)[0-9]*,.*\"mirror\":true,\"radius_mm\":-(200\\.0000000000|199\\.999999999)[0-9]*,.*\"termination\":\"convergence\""
            "-DEXPECT_FILES=${out}/mirror_paraboloid.lens;${out}/mirror_paraboloid.zmx" -P ${run_snell})
  set_tests_properties(snell_design_mirror_paraboloid PROPERTIES FIXTURES_SETUP snell_mirror_written)
  add_test(NAME snell_design_mirror_reads_back
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=lens -DARG=${out}/mirror_paraboloid.zmx
            -DOUTPUT=${out}/design_mirror_back.txt -DEXPECT_RC=0
            "-DSTDOUT_REGEX=1 +-200 +-1 +-100  mirror .*EFL 100 mm   BFL -100 mm   paraxial focus at z = -100 mm.*\n  0 deg +1261 .* 0\\.0000000000  0\\.0000000000\n"
            -P ${run_snell})
  set_tests_properties(snell_design_mirror_reads_back PROPERTIES FIXTURES_REQUIRED snell_mirror_written)
  set(design_out ${out}/design_oracle_b_out)
  set(design_pictures ${out}/design_spot-before.png ${out}/design_spot-after.png)
  add_test(NAME snell_design_out
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design -DARG=${oracle_b}
            "-DOPTION=--vary;2:conic;--field;0;--out;${design_out};--spot;${out}/design_spot.png"
            -DOUTPUT=${out}/design_out.txt -DEXPECT_RC=0 "-DSTDOUT_REGEX=wrote .*design_oracle_b_out\\.lens\n.*wrote .*design_oracle_b_out\\.zmx"
            "-DEXPECT_FILES=${design_out}.lens;${design_out}.zmx;${design_pictures}" -P ${run_snell})
  set_tests_properties(snell_design_out PROPERTIES FIXTURES_SETUP snell_design_written)
  foreach(ext lens zmx)
    add_test(NAME snell_design_out_reads_back_${ext}
      COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=lens -DARG=${design_out}.${ext} -DOPTION=--json
              -DOUTPUT=${out}/design_out_${ext}.json -DEXPECT_RC=0
              "-DSTDOUT_REGEX=\"efl_mm\":(100\\.0|99\\.9999999999)[0-9]*,.*\"fields\":\\[\\{\"angle_deg\":0\\.0,.*\"rms_radius_chief_mm\":[0-9.]+e-1[0-9],"
              -P ${run_snell})
    set_tests_properties(snell_design_out_reads_back_${ext} PROPERTIES FIXTURES_REQUIRED snell_design_written)
  endforeach()
  # The same lens made perfect by even-aspheric terms on the sphere instead: A4 comes out near the
  # r^4 term of the hyperboloid's sag, (K c^3)/8 = 2.25e-6 for K = -2.25, c = -1/50; the .zmx
  # holds it as EVENASPH PARM 2 and reads back.
  add_test(NAME snell_design_asphere_out
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design -DARG=${oracle_b}
            "-DOPTION=--vary;2:a4;--vary;2:a6;--vary;2:a8;--field;0;--out;${out}/design_asphere"
            -DOUTPUT=${out}/design_asphere.txt -DEXPECT_RC=0
            "-DSTDOUT_REGEX=2:a4 +0 +2\\.2(49|50)[0-9]*e-06\n.*RMS spot radius mm +[0-9.]+e-01 +[0-9.]+e-0[89]"
            "-DEXPECT_FILES=${out}/design_asphere.lens;${out}/design_asphere.zmx" -P ${run_snell})
  set_tests_properties(snell_design_asphere_out PROPERTIES FIXTURES_SETUP snell_design_asphere_written)
  add_test(NAME snell_design_asphere_reads_back
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=lens -DARG=${out}/design_asphere.zmx
            -DOUTPUT=${out}/design_asphere_zmx.txt -DEXPECT_RC=0 "-DSTDOUT_REGEX=EFL 100 mm" -P ${run_snell})
  set_tests_properties(snell_design_asphere_reads_back PROPERTIES FIXTURES_REQUIRED snell_design_asphere_written)
  if(TARGET snell::viz)
    add_test(NAME snell_design_layout
      COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design -DARG=${oracle_b}
              "-DOPTION=--vary;2:conic;--field;0;--layout;${out}/design_layout.png"
              -DOUTPUT=${out}/design_layout.txt -DEXPECT_RC=0 -DEXPECT_RC_WITHOUT_DISPLAY=1
              "-DEXPECT_FILES_WITH_DISPLAY=${out}/design_layout-before.png;${out}/design_layout-after.png"
              -P ${run_snell})
  endif()
  add_test(NAME snell_design_no_convergence
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design -DARG=${oracle_b}
            "-DOPTION=--vary;2:conic;--max-iterations;1;--json" -DOUTPUT=${out}/design_no_convergence.json
            -DEXPECT_RC=1 "-DSTDOUT_REGEX=\"termination\":\"no_convergence\"" -P ${run_snell})
  add_test(NAME snell_design_zmx_refuses_glass
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design
            -DARG=${CMAKE_SOURCE_DIR}/bench/data/cooke_triplet.json
            "-DOPTION=--vary;6:radius;--out;${out}/design_cooke" -DOUTPUT=${out}/design_cooke.txt -DEXPECT_RC=1
            "-DSTDERR_REGEX=--out .*design_cooke\\.zmx: write_zmx: .*surface 1: medium 'N-LAK9'.*cannot be named in a \\.zmx"
            "-DEXPECT_FILES=${out}/design_cooke.lens" -P ${run_snell})
  foreach(bad "0:conic|--vary 0:conic: surface 0 is not one of the lens's surfaces 1 to 2"
              "3:conic|--vary 3:conic: surface 3 is not one"
              "2:kurvature|--vary 2:kurvature: unknown parameter 'kurvature'"
              "1:a5|--vary 1:a5: unknown parameter 'a5'"
              "2:thickness|--vary 2:thickness: the thickness of the last surface"
              "x:conic|--vary x:conic: surface 'x' is not an integer"
              "2:conic:0:-3|--vary 2:conic:0:-3: bounds 0:-3 are not an interval"
              "1:radius:-10:10|--vary 1:radius:-10:10: radius bounds must both be finite")
    string(REPLACE "|" ";" pair "${bad}")
    list(GET pair 0 spec)
    list(GET pair 1 message)
    string(MAKE_C_IDENTIFIER "${spec}" id)
    add_test(NAME snell_design_bad_vary_${id}
      COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design -DARG=${oracle_b}
              "-DOPTION=--vary;${spec}" -DOUTPUT=${out}/design_bad_${id}.txt -DEXPECT_RC=2
              "-DSTDERR_REGEX=${message}" -P ${run_snell})
  endforeach()
  add_test(NAME snell_design_bad_hinge
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design -DARG=${oracle_b}
            "-DOPTION=--vary;2:conic;--min-edge;2:1@5" -DOUTPUT=${out}/design_bad_hinge.txt -DEXPECT_RC=2
            "-DSTDERR_REGEX=--min-edge 2:1@5: surface 2: a thickness hinge needs a gap after it" -P ${run_snell})
  add_test(NAME snell_design_no_vary
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design -DARG=${oracle_b}
            -DOUTPUT=${out}/design_no_vary.txt -DEXPECT_RC=2 "-DSTDERR_REGEX=no variable" -P ${run_snell})
  # A design file (data/oracle_b.design.json: the lens relative to it, a bounded conic, an EFL
  # target, an edge hinge) gives the same answer; --json on the command line adds to it; a key
  # that is not an option is refused, naming it.
  add_test(NAME snell_design_file
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design
            "-DOPTION=--design;${data}/oracle_b.design.json;--json" -DOUTPUT=${out}/design_file.json -DEXPECT_RC=0
            "-DSTDOUT_REGEX=\"operands\":\\[\\{\"after\":100\\.0,.*\"quantity\":\"efl\".*\"quantity\":\"edge_thickness_min\",\"surface\":1,.*\"variables\":\\[\\{\"after\":-2\\.2(50000000000|49999999999)[0-9]*,\"before\":0\\.0,\"lower\":-3\\.0,"
            -P ${run_snell})
  # Without --field the merit is over the file's fields (0 and 2 deg): 2 x 24 rays, both listed.
  add_test(NAME snell_design_file_fields
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design -DARG=${oracle_b}
            "-DOPTION=--vary;2:conic;--json" -DOUTPUT=${out}/design_file_fields.json -DEXPECT_RC=0
            "-DSTDOUT_REGEX=\"merit\":\\{\"arms\":6,\"epd_mm\":[0-9.]+,\"fields\":\\[\\{\"angle_deg\":0\\.0,\"weight\":1\\.0\\},\\{\"angle_deg\":2\\.0,\"weight\":1\\.0\\}\\],.*\"stop_surface\":1,.*\"rays\":48,"
            -P ${run_snell})
  # Progress: one line per iteration on standard error (not a terminal under CTest: plain lines).
  add_test(NAME snell_design_progress
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design -DARG=${oracle_b}
            "-DOPTION=--vary;2:conic;--field;0" -DOUTPUT=${out}/design_progress.txt -DEXPECT_RC=0
            "-DSTDERR_REGEX=optimising\nsnell design: iteration 1: merit [0-9.]+e[-+][0-9]+, step [0-9.]+e[-+][0-9]+, [0-9.]+ s\nsnell design: iteration 2: merit .*\nsnell design: lens design: CONVERGENCE"
            -P ${run_snell})
  # Ctrl-C: SNELL_DESIGN_TEST_SIGINT_AFTER=2 (a testing aid) raises SIGINT from the iteration
  # callback after iteration 2; the handler's flag stops the solve, the best lens so far is
  # reported ("interrupted") and written, exit status 130; the .lens reads back.
  set(design_int ${out}/design_interrupted)
  add_test(NAME snell_design_interrupted
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design -DARG=${oracle_b}
            "-DOPTION=--vary;2:conic;--field;0;--out;${design_int};--json" -DOUTPUT=${out}/design_interrupted.json
            -DEXPECT_RC=130
            "-DSTDOUT_REGEX=\"interrupted\":true,\"iterations\":2,.*\"termination\":\"interrupted\".*\"written\":\\{\"lens\":\"[^\"]*design_interrupted\\.lens\",\"zmx\":\"[^\"]*design_interrupted\\.zmx\"\\}"
            "-DSTDERR_REGEX=iteration 2: .*\nsnell design: interrupted: the best lens so far is reported and written\nsnell design: lens design: USER_STOPPED after 2 iterations"
            "-DEXPECT_FILES=${design_int}.lens;${design_int}.zmx" -P ${run_snell})
  set_tests_properties(snell_design_interrupted PROPERTIES ENVIRONMENT SNELL_DESIGN_TEST_SIGINT_AFTER=2
                       FIXTURES_SETUP snell_design_interrupted_written)
  add_test(NAME snell_design_interrupted_reads_back
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=lens -DARG=${design_int}.lens -DOPTION=--json
            -DOUTPUT=${out}/design_interrupted_lens.json -DEXPECT_RC=0
            "-DSTDOUT_REGEX=\"fields\":\\[\\{\"angle_deg\":0\\.0,.*\"rms_radius_chief_mm\":[0-9.]+e-0[0-9]," -P ${run_snell})
  set_tests_properties(snell_design_interrupted_reads_back PROPERTIES FIXTURES_REQUIRED snell_design_interrupted_written)
  # The achromat of docs/DESIGN.md from a .lens with the F, d and C lines: the merit is over the
  # three (72 rays), the polychromatic RMS falls from 5.6e-2 to ~1.9e-3 mm, the EFL is held at 100.
  add_test(NAME snell_design_achromat
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design -DARG=${data}/achromat_doublet.lens
            "-DOPTION=--vary;1:thickness;--vary;2:radius;--vary;3:radius;--vary;4:curvature;--efl;100;--max-iterations;100;--json"
            -DOUTPUT=${out}/design_achromat.json -DEXPECT_RC=0
            "-DSTDOUT_REGEX=\"efl_after_mm\":(100\\.0|99\\.9999)[0-9]*,.*\"final_rms_mm\":0\\.00(1[89]|2[0-4])[0-9]*,.*\"initial_rms_mm\":0\\.056[0-9]*,.*\"wavelengths\":\\[\\{\"primary\":false,\"um\":0\\.4861327,\"weight\":1\\.0\\},\\{\"primary\":true,\"um\":0\\.5875618,\"weight\":1\\.0\\},\\{\"primary\":false,\"um\":0\\.6562725,\"weight\":1\\.0\\}\\].*\"rays\":72,.*\"termination\":\"convergence\""
            -P ${run_snell})
  # --primary-wavelength narrows the achromat's merit to the d line alone: 24 rays, one wavelength.
  add_test(NAME snell_design_primary_wavelength
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design -DARG=${data}/achromat_doublet.lens
            "-DOPTION=--vary;2:radius;--primary-wavelength;--json" -DOUTPUT=${out}/design_primary.json -DEXPECT_RC=0
            "-DSTDOUT_REGEX=\"wavelengths\":\\[\\{\"primary\":true,\"um\":0\\.5875618,\"weight\":1\\.0\\}\\],.*\"rays\":24,"
            -P ${run_snell})
  # The same from a design file (data/achromat_primary.design.json), which also asks for ray aiming.
  add_test(NAME snell_design_file_flags
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design
            "-DOPTION=--design;${data}/achromat_primary.design.json" -DOUTPUT=${out}/design_file_flags.json -DEXPECT_RC=0
            "-DSTDOUT_REGEX=\"ray_aiming\":true,.*\"wavelengths\":\\[\\{\"primary\":true,\"um\":0\\.5875618,\"weight\":1\\.0\\}\\],.*\"rays\":24,"
            -P ${run_snell})
  # A finite object and a stop behind the lens (surface 3), three weighted wavelengths, two
  # object-height fields: launched through Beam, no longer refused.
  add_test(NAME snell_design_finite_object
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design -DARG=${data}/singlet_finite_object.lens
            "-DOPTION=--vary;1:radius;--vary;2:radius;--json" -DOUTPUT=${out}/design_finite_object.json -DEXPECT_RC=0
            "-DSTDOUT_REGEX=\"merit\":\\{\"arms\":6,\"epd_mm\":[0-9.]+,\"fields\":\\[\\{\"object_height_mm\":0\\.0,\"weight\":1\\.0\\},\\{\"object_height_mm\":20\\.0,\"weight\":1\\.0\\}\\],.*\"stop_surface\":3,.*\"weight\":2\\.0.*\"rays\":144,.*\"termination\":\"convergence\""
            -P ${run_snell})
  # The new operands. --wavefront with --ray-weight 0: a pure RMS-wavefront merit finds oracle (b)'s
  # conic K = -n^2 too, with the wavefront error at the rounding floor; --bfl 90 bends the back
  # surface to R = -45 (BFL = -R/(n - 1) for the flat front); a design file with "wavefront" and
  # "bfl" (radius and conic free) lands on R = -50, K = -2.25; the file's field weights (2:0.5)
  # are the merit's.
  add_test(NAME snell_design_wavefront
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design -DARG=${oracle_b}
            "-DOPTION=--vary;2:conic;--field;0;--ray-weight;0;--wavefront;--json" -DOUTPUT=${out}/design_wavefront.json -DEXPECT_RC=0
            "-DSTDOUT_REGEX=\"operands\":\\[\\{\"after\":[0-9.]+e-1[0-9],\"before\":0\\.003[0-9]*,\"quantity\":\"wavefront_rms\",\"target\":0\\.0,\"weight\":1\\.0\\}\\].*\"termination\":\"convergence\".*\"variables\":\\[\\{\"after\":-2\\.2(50000000000|49999999999)[0-9]*,"
            -P ${run_snell})
  add_test(NAME snell_design_bfl
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design -DARG=${oracle_b}
            "-DOPTION=--vary;2:radius;--field;0;--ray-weight;0;--bfl;90" -DOUTPUT=${out}/design_bfl.txt -DEXPECT_RC=0
            "-DSTDOUT_REGEX=2:radius +-50 +-45(\\.0000000000[0-9]*|\\.99999999999[0-9]*)?\n.*bfl \\(target 90\\) +100 +(90|89\\.9999999999[0-9]*)\n"
            -P ${run_snell})
  add_test(NAME snell_design_file_new_operands
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design
            "-DOPTION=--design;${data}/oracle_b_wavefront.design.json;--json" -DOUTPUT=${out}/design_file_new_operands.json -DEXPECT_RC=0
            "-DSTDOUT_REGEX=\"quantity\":\"bfl\".*\"quantity\":\"wavefront_rms\".*\"termination\":\"convergence\".*\"variables\":\\[\\{\"after\":-(50|49\\.99999999999)[0-9.]*,.*\\{\"after\":-2\\.2(5000000000|4999999999)[0-9]*,"
            -P ${run_snell})
  add_test(NAME snell_design_field_weights
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design -DARG=${data}/plano_convex_weighted_fields.lens
            "-DOPTION=--vary;2:conic;--json" -DOUTPUT=${out}/design_field_weights.json -DEXPECT_RC=0
            "-DSTDOUT_REGEX=\"fields\":\\[\\{\"angle_deg\":0\\.0,\"weight\":1\\.0\\},\\{\"angle_deg\":2\\.0,\"weight\":0\\.5\\}\\],"
            -P ${run_snell})
  add_test(NAME snell_design_bad_bfl
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design -DARG=${oracle_b}
            "-DOPTION=--vary;2:radius;--bfl;90:-1" -DOUTPUT=${out}/design_bad_bfl.txt -DEXPECT_RC=2
            "-DSTDERR_REGEX=--bfl 90:-1: expected B\\[:W\\]" -P ${run_snell})
  add_test(NAME snell_design_file_bad_key
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design
            "-DOPTION=--design;${data}/bad_key.design.json" -DOUTPUT=${out}/design_file_bad_key.txt -DEXPECT_RC=2
            "-DSTDERR_REGEX=bad_key.design.json: \"varry\": unknown key" -P ${run_snell})
  # A bad lens file: exit status non-zero, the existing --out targets untouched. (Not run in a
  # build without design.)
  add_test(NAME snell_design_bad_file_leaves_output
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design -DARG=${data}/bad_negative_thickness.lens
            "-DOPTION=--vary;2:conic;--out;${out}/untouched/existing_design"
            "-DEXISTING=${out}/untouched/existing_design.lens;${out}/untouched/existing_design.zmx"
            -DOUTPUT=${out}/design_bad_file.txt "-DSTDERR_REGEX=bad_negative_thickness.lens:9: "
            -P ${untouched_output})
  add_test(NAME snell_design_missing_file
    COMMAND ${CMAKE_COMMAND} -DSNELL=$<TARGET_FILE:snell> -DCOMMAND=design -DARG=${data}/no_such_lens.lens
            "-DOPTION=--vary;1:conic" -DOUTPUT=${out}/design_missing.txt -DEXPECT_RC=2
            "-DSTDERR_REGEX=no_such_lens.lens: cannot read" -P ${run_snell})
endif()
