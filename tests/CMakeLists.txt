find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(unit_tests
  unit/test_shading.cpp
  unit/test_mesh.cpp
  unit/test_shader_preprocessor.cpp
  unit/test_formats.cpp
  unit/test_animation.cpp
  unit/test_gltf_scene.cpp
  unit/test_culling.cpp
  unit/test_tour.cpp
  unit/test_view_state.cpp
)
target_link_libraries(unit_tests PRIVATE edelweiss_core GTest::gtest_main)
target_compile_definitions(unit_tests PRIVATE EDELWEISS_TOUR_FILE="${CMAKE_SOURCE_DIR}/assets/tour.txt")
if(EDELWEISS_BAKE_ASSETS)
  target_compile_definitions(unit_tests PRIVATE EDELWEISS_ASSET_DIR="${CMAKE_BINARY_DIR}/assets")
  add_dependencies(unit_tests assets)
endif()
gtest_discover_tests(unit_tests DISCOVERY_TIMEOUT 60)

add_executable(bake_tests unit/test_bake.cpp unit/test_poses.cpp)
target_link_libraries(bake_tests PRIVATE edelweiss_bake_lib GTest::gtest_main)
target_compile_definitions(bake_tests PRIVATE EDELWEISS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(EDELWEISS_BAKE_ASSETS)
  target_compile_definitions(bake_tests PRIVATE EDELWEISS_ASSET_DIR="${CMAKE_BINARY_DIR}/assets")
  add_dependencies(bake_tests assets)
endif()
gtest_discover_tests(bake_tests DISCOVERY_TIMEOUT 60)

# The scene against the Khronos glTF validator (npm gltf-validator, fetched into the build).
find_program(NPM npm)
find_program(NODE node)
if(EDELWEISS_BAKE_ASSETS AND NPM AND NODE)
  set(GLTF_VALIDATOR ${CMAKE_BINARY_DIR}/node/node_modules/gltf-validator)
  add_custom_command(OUTPUT ${GLTF_VALIDATOR}/package.json
    COMMAND ${NPM} install --no-audit --no-fund --prefix ${CMAKE_BINARY_DIR}/node gltf-validator@2.0.0-dev.3.10
    COMMENT "Fetching the Khronos glTF validator"
    VERBATIM)
  add_custom_target(gltf_validator ALL DEPENDS ${GLTF_VALIDATOR}/package.json)
  add_test(NAME assets.scene_validates
    COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/validate_gltf.mjs ${GLTF_VALIDATOR} ${CMAKE_BINARY_DIR}/assets/museum.gltf)
endif()

# GL tests render headless through EGL (llvmpipe on the CI machines), small frames.
add_executable(gl_tests
  gl/test_lighting.cpp
  gl/test_pcf.cpp
  gl/test_bloom.cpp
  gl/test_tonemap.cpp
  gl/test_frame.cpp
  gl/test_shader_errors.cpp
  gl/test_context.cpp
  gl/test_gbuffer.cpp
  gl/test_materials.cpp
  gl/test_textures.cpp
  gl/test_scene_features.cpp
  gl/test_debug_views.cpp
)
target_compile_definitions(gl_tests PRIVATE
  EDELWEISS_TEST_SHADER_DIR="${CMAKE_CURRENT_SOURCE_DIR}/shaders"
  EDELWEISS_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
if(EDELWEISS_BAKE_ASSETS)  # the museum's tour, frame by frame against its goldens
  target_sources(gl_tests PRIVATE gl/test_tour_goldens.cpp)
  target_compile_definitions(gl_tests PRIVATE EDELWEISS_ASSET_DIR="${CMAKE_BINARY_DIR}/assets"
                                              EDELWEISS_TOUR_FILE="${CMAKE_SOURCE_DIR}/assets/tour.txt")
  add_dependencies(gl_tests assets)
endif()
target_include_directories(gl_tests PRIVATE gl)
target_link_libraries(gl_tests PRIVATE edelweiss_bake_lib GTest::gtest_main)  # the baker's compressors make test DDS
gtest_discover_tests(gl_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "EGL_PLATFORM=surfaceless")

# The executable itself: a headless frame, bad options, and the window path under Xvfb.
add_test(NAME cli.frame_writes_png
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:edelweiss> -DSCENE=test-room -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_frame.png
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_frame.cmake)
if(EDELWEISS_BAKE_ASSETS)  # the default scene, the baked museum, exists only where the build baked it
  add_test(NAME cli.frame_of_the_museum
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:edelweiss> -DSCENE=museum -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_museum.png
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_frame.cmake)
  set_tests_properties(cli.frame_of_the_museum PROPERTIES DEPENDS assets.scene_validates)
  # The tour's frame 263 at 160x90: with the statues' maps filtered anisotropically, llvmpipe
  # (Mesa 22.3) never finished it (GBufferSettings::anisotropicModels). A hang fails by the timeout.
  add_test(NAME cli.frame_where_llvmpipe_aniso_hung
    COMMAND $<TARGET_FILE:edelweiss> --headless --width 160 --height 90 --no-overlay
            --eye -5.00215626 2.23175526 4.8346405 --look 0 1.20000005 0 frame --out ${CMAKE_CURRENT_BINARY_DIR}/cli_aniso_pose.png)
  set_tests_properties(cli.frame_where_llvmpipe_aniso_hung PROPERTIES TIMEOUT 60 ENVIRONMENT "EGL_PLATFORM=surfaceless")
  # The tour's frame 2859 at 32x18 (flying from 'aniso' to 'instancing'): a helper pixel's uv on
  # the floor, extrapolated without bound, and llvmpipe's anisotropic filter never returned
  # (boundedUv in shaders/gbuffer/gbuffer.frag).
  add_test(NAME cli.tour_frame_where_llvmpipe_aniso_hung_on_the_floor
    COMMAND $<TARGET_FILE:edelweiss> --headless --width 32 --height 18 tour --dump-exr ${CMAKE_CURRENT_BINARY_DIR} --frame 2859)
  set_tests_properties(cli.tour_frame_where_llvmpipe_aniso_hung_on_the_floor PROPERTIES TIMEOUT 60 ENVIRONMENT "EGL_PLATFORM=surfaceless")
endif()
# Bad input: each gives one message naming what is wrong, and a non-zero exit.
function(cli_fails name expect)
  cmake_parse_arguments(F "" "ENV" "ARGS" ${ARGN})
  add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:edelweiss> "-DARGS=${F_ARGS}" "-DEXPECT=${expect}"
           "-DENV=${F_ENV}" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_fails.cmake)
endfunction()
cli_fails(rejects_bad_tonemap "unknown tonemap operator 'nonsense' \\(linear, reinhard, aces\\)"
          ARGS --headless --tonemap nonsense frame)
cli_fails(rejects_bad_width "--width: Value 0 not in range 1 to 16384" ARGS --headless --width 0 frame)
cli_fails(names_a_missing_output_directory "edelweiss: /nonexistent-edelweiss/x.png: the directory /nonexistent-edelweiss does not exist"
          ARGS --headless --width 32 --height 18 frame --out /nonexistent-edelweiss/x.png)
cli_fails(names_a_missing_shader "cannot read shader file '[a-z/]+\\.vert' \\(shader root /nonexistent-edelweiss\\)"
          ENV EDELWEISS_SHADERS=/nonexistent-edelweiss ARGS --headless --width 32 --height 18 frame)
# A user's glTF: drawn, with one warning line per unsupported feature, however often it occurs.
function(cli_expect name)
  cmake_parse_arguments(F "" "" "ARGS;EXPECT" ${ARGN})
  add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:edelweiss> "-DARGS=${F_ARGS}" "-DEXPECT=${F_EXPECT}"
           -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake)
endfunction()
cli_expect(draws_a_user_gltf ARGS --headless --gl-debug --width 160 --height 90 --scene ${CMAKE_CURRENT_SOURCE_DIR}/data/box.gltf
           --stats frame --out ${CMAKE_CURRENT_BINARY_DIR}/cli_box.png
           EXPECT "instances: 2 drawn, 0 culled, in 2 draw calls" "wrote [^\n]*cli_box.png")
cli_expect(warns_once_per_unsupported_feature ARGS --headless --gl-debug --width 160 --height 90 --scene
           ${CMAKE_CURRENT_SOURCE_DIR}/data/skinned.gltf frame --frames 3
           EXPECT "warning: [^\n]*skinned.gltf: skins are not supported" "warning: [^\n]*skinned.gltf: animations are not supported")
cli_fails(names_a_missing_museum "no museum at /nonexistent-edelweiss/museum.gltf: bake it with"
          ARGS --headless --width 32 --height 18 --assets /nonexistent-edelweiss frame)
cli_fails(names_a_bad_scene "--scene nowhere: not a scene name \\(museum, test-room\\) nor a .gltf or .glb file"
          ARGS --headless --width 32 --height 18 --scene nowhere frame)
cli_fails(names_an_unknown_effect "unknown effect 'glow' \\(normal-map, specular-map, parallax, pom, aniso, culling, animation, bloom, shadows\\)"
          ARGS --headless --width 32 --height 18 --disable glow frame)
if(EDELWEISS_BAKE_ASSETS)  # the contact sheet: one labelled frame per tour stop of the museum
  find_program(OIIOTOOL oiiotool)  # Debian package openimageio-tools (.ci/packages.txt)
  if(OIIOTOOL)
    add_test(NAME cli.writes_a_contact_sheet
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:edelweiss> -DOIIOTOOL=${OIIOTOOL} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_sheet.png
              -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_sheet.cmake)
  endif()
endif()
# Inspecting a frame (debug_views/): a grid of every view, the probe's JSON and an EXR dump that
# OpenEXR's own exrinfo reads with its three parts; a bad view name and a missing dump directory.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/cli_dump)
cli_expect(inspects_a_frame ARGS --headless --gl-debug --width 160 --height 90 --scene test-room frame --view grid
           --probe 80,60 --dump-exr ${CMAKE_CURRENT_BINARY_DIR}/cli_dump --out ${CMAKE_CURRENT_BINARY_DIR}/cli_grid.png
           EXPECT "\"pcf\": " "\"GBuffer.Depth\": {" "wrote [^\n]*cli_dump/frame_00000.exr" "wrote [^\n]*cli_grid.png")
find_program(EXRINFO exrinfo)
if(EXRINFO)
  add_test(NAME cli.exr_dump_reads_in_exrinfo COMMAND ${EXRINFO} -v ${CMAKE_CURRENT_BINARY_DIR}/cli_dump/frame_00000.exr)
  set_tests_properties(cli.exr_dump_reads_in_exrinfo PROPERTIES DEPENDS cli.inspects_a_frame
                       PASS_REGULAR_EXPRESSION "part 2: Shadow.*'Shadow.Depth.Z': float")
endif()
# One tour frame into an EXR: frame 15 of tests/data/dump_tour.txt at --fps 10 flies to 'far', 25 dwells
# there; a frame past the tour's end and a missing directory are refused before anything is drawn.
find_program(EXRHEADER exrheader)
if(EXRHEADER)
  foreach(case "15;flight;1.5" "25;dwell;2.5")
    list(GET case 0 frame)
    list(GET case 1 phase)
    list(GET case 2 seconds)
    add_test(NAME cli.tour_dumps_frame_${frame}
      COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:edelweiss> -DEXRHEADER=${EXRHEADER} -DTOUR=${CMAKE_CURRENT_SOURCE_DIR}/data/dump_tour.txt
              -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_tour_dump_${frame} -DFRAME=${frame} -DSTOP=far -DPHASE=${phase} -DSECONDS=${seconds}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_tour_dump.cmake)
  endforeach()
endif()
cli_fails(tour_names_a_frame_past_its_end "--frame 40: the tour has 40 frames at --fps 10, 0 to 39"
          ARGS --headless --scene test-room tour --tour ${CMAKE_CURRENT_SOURCE_DIR}/data/dump_tour.txt --fps 10
               --dump-exr ${CMAKE_CURRENT_BINARY_DIR} --frame 40)
cli_fails(tour_names_a_missing_dump_directory "--dump-exr /nonexistent-edelweiss: the directory does not exist"
          ARGS --headless --scene test-room tour --dump-exr /nonexistent-edelweiss --frame 0)
cli_fails(tour_frame_needs_a_dump "--frame requires --dump-exr"
          ARGS --headless --scene test-room tour --frame 3)
cli_fails(names_a_bad_view "--view: no debug view 'GBuffer.Nope' \\(views: [^)]*GBuffer.Albedo, GBuffer.Normal, GBuffer.Specular:intensity"
          ARGS --headless --width 32 --height 18 --scene test-room frame --view GBuffer.Nope)
cli_fails(names_a_missing_dump_directory "--dump-exr /nonexistent-edelweiss: the directory does not exist"
          ARGS --headless --width 32 --height 18 --scene test-room frame --dump-exr /nonexistent-edelweiss)
# A dump past a file-size limit (the shell's ulimit, as a user sets it): one message naming the
# file, and nothing left in the directory.
add_test(NAME cli.dump_under_a_file_size_limit
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:edelweiss> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_fsize -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_fsize.cmake)
# The same for the frame's PNG (written first): OpenImageIO's PNG writer reports no failed write.
add_test(NAME cli.png_under_a_file_size_limit
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:edelweiss> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_fsize_png -DNAME=frame\\.png -DLIMIT=16
          -DARGS=--out\;${CMAKE_CURRENT_BINARY_DIR}/cli_fsize_png/frame.png -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_fsize.cmake)
# The tour: headless frames (and a video), one stop, and a DISPLAY that does not answer.
function(cli_tour name frames)
  cmake_parse_arguments(F "BY_SECONDS" "ENV;EXPECT" "ARGS" ${ARGN})
  add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:edelweiss> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_${name}
           -DFRAMES=${frames} "-DARGS=${F_ARGS}" "-DENV=${F_ENV}" "-DEXPECT=${F_EXPECT}" -DBY_SECONDS=${F_BY_SECONDS}
           -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_tour.cmake)
endfunction()
cli_tour(tour_writes_frames_and_a_video 4)
# --stop renders that stop's dwell: dump_tour.txt's 'far' dwells from 2 s.
cli_tour(tour_renders_one_stop 3 ARGS --tour ${CMAKE_CURRENT_SOURCE_DIR}/data/dump_tour.txt --stop far --fps 10
         EXPECT "frame 1/3 at 2.00 s, at 'far'.*frame 3/3 at 2.20 s, at 'far'")
cli_tour(tour_warns_of_an_eye_outside_the_room 2 ARGS --tour ${CMAKE_CURRENT_SOURCE_DIR}/data/stray_tour.txt
         EXPECT "warning: [^\n]*stray_tour.txt: stop 'outside' puts the eye outside the room at 2.00 s \\(-2.50 1.20 9.00\\)")
cli_fails(tour_names_an_out_it_cannot_make "^edelweiss: --out /proc/edelweiss-tour: cannot create the directory"
          ARGS --headless --scene test-room tour --out /proc/edelweiss-tour)
cli_tour(tour_goes_on_headless_without_a_display 2 ENV DISPLAY=:4711
         EXPECT "no display answers at DISPLAY=:4711 \\(glfwInit failed\\); going on headless")
# --seconds, meant for the window, bounds the tour that went headless too (it rendered the whole
# tour): 0.5 s at 10 frames a second.
cli_fails(names_a_seconds_that_is_not_positive "--seconds: needs a positive number of seconds, not '-1'"
          ARGS --headless --width 32 --height 18 --scene test-room tour --frames 1 --out ${CMAKE_CURRENT_BINARY_DIR}/cli_seconds
               --seconds -1)
cli_tour(tour_without_a_display_keeps_to_its_seconds 5 BY_SECONDS ENV DISPLAY=:4711 ARGS --seconds 0.5 --fps 10)
# Any --seconds above 0 keeps the first frame (under 1e-9 s the tour had none, and ffmpeg failed).
cli_tour(tour_keeps_its_first_frame_at_any_seconds 1 BY_SECONDS ARGS --seconds 1e-12 --fps 10)
cli_fails(names_a_bad_tour_line "bad_tour.txt:5:11: 'look' needs 3 numbers, found 2 values"
          ARGS --headless tour --tour ${CMAKE_CURRENT_SOURCE_DIR}/data/bad_tour.txt)
# An empty --stop (a ;-list cannot carry an empty argument, so through sh): one message, exit > 0.
add_test(NAME cli.names_an_empty_stop COMMAND sh -c "\"$0\" --headless tour --stop '' 2>&1; echo exit $?" $<TARGET_FILE:edelweiss>)
set_tests_properties(cli.names_an_empty_stop PROPERTIES PASS_REGULAR_EXPRESSION "--stop: needs a stop's name.*exit [1-9]")
cli_fails(names_an_unknown_stop "the tour has no stop 'lobby' \\(instancing, culling, bloom,"
          ARGS --headless tour --stop lobby)
# RenderDoc and apitrace (CI installs both, so these run rather than skip): one headless frame each,
# checked for the passes as named markers and every GL object labelled.
cli_fails(capture_says_how_to_get_renderdoc "--capture needs RenderDoc in the process from the start: run under `LD_PRELOAD="
          ARGS --headless --width 32 --height 18 --scene test-room frame --capture ${CMAKE_CURRENT_BINARY_DIR}/no_renderdoc.rdc)
# Debian's python3 (/usr/bin), not one earlier on PATH: python3-renderdoc is built for it alone.
set(preload "")
if(EDELWEISS_SANITIZE)  # a preloaded library goes after the ASan runtime, which must come first
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE preload OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
add_test(NAME tools.renderdoc_capture
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/renderdoc_capture.py $<TARGET_FILE:edelweiss> ${CMAKE_CURRENT_BINARY_DIR}/renderdoc
          ${preload})
# Not under ASan: there egltrace.so aborts inside the real libEGL's first eglQueryString with
# "free(): invalid size", before any frame (measured, apitrace 11.1): the tracer, not Edelweiss.
if(NOT EDELWEISS_SANITIZE)
  add_test(NAME tools.apitrace_frame
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/apitrace_frame.py $<TARGET_FILE:edelweiss> ${CMAKE_CURRENT_BINARY_DIR}/apitrace)
endif()
find_program(XVFB_RUN xvfb-run)
if(XVFB_RUN)
  add_test(NAME cli.window_matches_headless
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/window_matches_headless.sh $<TARGET_FILE:edelweiss> ${CMAKE_CURRENT_BINARY_DIR})
  if(EDELWEISS_SANITIZE)
    # glfwTerminate unloads Mesa's GLX driver, which leaks 112 bytes on the way out; with the
    # library gone LeakSanitizer cannot name it, so no suppression can match. Memory errors and
    # undefined behaviour are still checked.
    set_tests_properties(cli.window_matches_headless PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
  find_program(XDOTOOL xdotool)
  if(XDOTOOL AND EDELWEISS_BAKE_ASSETS)  # the window's tour keys, injected (the tour needs the museum)
    add_test(NAME cli.window_tour_keys
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/window_keys.sh $<TARGET_FILE:edelweiss> ${CMAKE_CURRENT_BINARY_DIR}/window_keys.log)
  endif()
endif()

if(EDELWEISS_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(edelweiss_bench bench/bench_frame.cpp)
  target_link_libraries(edelweiss_bench PRIVATE edelweiss_core benchmark::benchmark)
  if(EDELWEISS_BAKE_ASSETS)
    target_compile_definitions(edelweiss_bench PRIVATE EDELWEISS_ASSET_DIR="${CMAKE_BINARY_DIR}/assets")
  endif()
  add_executable(edelweiss_bench_animation bench/bench_animation.cpp)
  target_link_libraries(edelweiss_bench_animation PRIVATE edelweiss_core benchmark::benchmark)
  if(EDELWEISS_BAKE_ASSETS)
    target_compile_definitions(edelweiss_bench_animation PRIVATE EDELWEISS_ASSET_DIR="${CMAKE_BINARY_DIR}/assets")
    add_executable(scene_load_bench bench/bench_scene_load.cpp)
    target_compile_definitions(scene_load_bench PRIVATE EDELWEISS_ASSET_DIR="${CMAKE_BINARY_DIR}/assets")
    target_link_libraries(scene_load_bench PRIVATE edelweiss_core benchmark::benchmark)
    add_dependencies(scene_load_bench assets)
    add_executable(first_frame_bench bench/bench_first_frame.cpp)
    target_compile_definitions(first_frame_bench PRIVATE EDELWEISS_ASSET_DIR="${CMAKE_BINARY_DIR}/assets")
    target_link_libraries(first_frame_bench PRIVATE edelweiss_core)
    add_dependencies(first_frame_bench assets)
  endif()
endif()
