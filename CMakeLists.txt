cmake_minimum_required(VERSION 3.25)
project(Edelweiss VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(EDELWEISS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EDELWEISS_TESTS "Build the tests" ON)
option(EDELWEISS_BENCH "Build the benchmarks" ON)

if(EDELWEISS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(glfw3 3.3 REQUIRED)
find_package(glm REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(CLI11 REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(nlohmann_json REQUIRED)
# OpenImageIO through pkg-config: Debian 12's CMake config names /usr/include/opencv4, which
# exists only with libopencv-dev installed.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_path(RENDERDOC_INCLUDE_DIR renderdoc_app.h)  # the in-app API header behind --capture
if(NOT RENDERDOC_INCLUDE_DIR)
  message(FATAL_ERROR "renderdoc_app.h not found: apt-get install librenderdoc-dev")
endif()

set(EDELWEISS_FONT "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf" CACHE FILEPATH "Overlay font (fonts-dejavu-core)")

add_library(edelweiss_core STATIC
  src/gl/gl.cpp
  src/gl/context.cpp
  src/gl/shader.cpp
  src/gl/profiler.cpp
  src/render_graph.cpp
  src/mesh.cpp
  src/scene.cpp
  src/shading.cpp
  src/renderer.cpp
  src/texture.cpp
  src/culling.cpp
  src/draw_list.cpp
  src/image_io.cpp
  src/file_io.cpp
  src/mesh_format.cpp
  src/animation.cpp
  src/dds.cpp
  src/gltf_scene.cpp
  src/ui.cpp
  src/tour.cpp
  src/video.cpp
  src/capture.cpp
  passes/shadow.cpp
  passes/gbuffer.cpp
  passes/lighting.cpp
  passes/bloom.cpp
  passes/tonemap.cpp
  passes/overlay.cpp
  debug_views/views.cpp
  debug_views/view_pass.cpp
  debug_views/exr_dump.cpp
  debug_views/probe.cpp
  debug_views/inspector.cpp
)
target_include_directories(edelweiss_core PUBLIC src passes shaders ${CMAKE_SOURCE_DIR})
target_include_directories(edelweiss_core PRIVATE ${RENDERDOC_INCLUDE_DIR})
# The shader root only where it is read, so that a checkout elsewhere recompiles one file.
set_source_files_properties(src/gl/shader.cpp PROPERTIES
  COMPILE_DEFINITIONS EDELWEISS_SHADER_DIR="${CMAKE_SOURCE_DIR}/shaders")
target_compile_definitions(edelweiss_core PUBLIC
  EDELWEISS_FONT="${EDELWEISS_FONT}"
  GLM_FORCE_XYZW_ONLY)
target_compile_options(edelweiss_core PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(edelweiss_core PUBLIC
  PkgConfig::EPOXY PkgConfig::EGL PkgConfig::IMGUI glfw glm::glm
  PkgConfig::OIIO OpenEXR::OpenEXR TinyGLTF::TinyGLTF meshoptimizer::meshoptimizer
  nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})

add_executable(edelweiss src/main.cpp)
target_compile_options(edelweiss PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(edelweiss PRIVATE edelweiss_core CLI11::CLI11)
# Where `edelweiss` finds the museum by default: this build's baked assets (--assets for others).
target_compile_definitions(edelweiss PRIVATE EDELWEISS_ASSET_DIR="${CMAKE_BINARY_DIR}/assets"
                                             EDELWEISS_TOUR_FILE="${CMAKE_SOURCE_DIR}/assets/tour.txt")

# The asset baker: sculpts, reduction, atlas, baking, compression, the scene.
add_library(edelweiss_bake_lib STATIC
  src/bake/sculpt.cpp
  src/bake/surface_nets.cpp
  src/bake/ply.cpp
  src/bake/reduce.cpp
  src/bake/atlas.cpp
  src/bake/bake_maps.cpp
  src/bake/raycast.cpp
  src/bake/textures.cpp
  src/bake/fidelity.cpp
  src/bake/scene_gltf.cpp
  src/bake/materials.cpp
  src/bake/json_file.cpp
  src/bake/poses.cpp
)
target_include_directories(edelweiss_bake_lib PUBLIC src/bake)
target_compile_options(edelweiss_bake_lib PRIVATE -Wall -Wextra -Wpedantic)
find_package(ZLIB REQUIRED)
find_package(embree 3 REQUIRED)
# libsquish by hand: Debian 12's libsquish.pc says includedir=/include.
find_path(SQUISH_INCLUDE_DIR squish.h REQUIRED)
find_library(SQUISH_LIBRARY squish REQUIRED)
target_include_directories(edelweiss_bake_lib PRIVATE ${SQUISH_INCLUDE_DIR})
target_link_libraries(edelweiss_bake_lib PUBLIC edelweiss_core ZLIB::ZLIB embree ${SQUISH_LIBRARY})
find_package(Threads REQUIRED)
add_executable(edelweiss-bake src/bake/main.cpp)
target_compile_options(edelweiss-bake PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(edelweiss-bake PRIVATE edelweiss_bake_lib CLI11::CLI11 Threads::Threads)

option(EDELWEISS_BAKE_ASSETS "Bake the museum's assets as part of the build" ON)
if(EDELWEISS_BAKE_ASSETS)
  add_subdirectory(assets)
endif()

if(EDELWEISS_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
