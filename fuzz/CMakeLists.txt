# libFuzzer targets (configure with -DPRISM_FUZZ=ON and clang; scripts/fuzz.sh does both). Only the
# engine's CPU-side file handling is built, instrumented for coverage, ASan and UBSan: the scene
# parser, the OBJ/glTF loaders and the BVH, image and environment reading. The libraries they call
# (OpenImageIO, OpenEXR, libpng, tinyobjloader, tinygltf) are the system's shared builds, so their
# insides are not instrumented: a crash there is still caught (ASan's SEGV handler), a silent
# out-of-bounds read there is not; nlohmann_json is header-only and is instrumented.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PRISM_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

set(engine ${PROJECT_SOURCE_DIR}/engine)
add_library(prism_fuzz_core STATIC
  ${engine}/base/atomic_file.cpp ${engine}/base/host_image.cpp ${engine}/base/strings.cpp
  ${engine}/scene/scene_file.cpp ${engine}/scene/animation.cpp ${engine}/scene/containment.cpp ${engine}/scene/mesh.cpp ${engine}/scene/tangents.cpp
  ${engine}/scene/shapes.cpp ${engine}/scene/obj_loader.cpp ${engine}/scene/gltf_loader.cpp ${engine}/scene/gltf_scene.cpp
  ${engine}/scene/bvh.cpp ${engine}/io/image_io.cpp ${engine}/io/paths.cpp ${engine}/io/cube_sampling.cpp
  ${engine}/io/cube_exr.cpp ${engine}/io/exr_header.cpp ${engine}/io/environment_io.cpp
  targets.cpp)
target_include_directories(prism_fuzz_core PUBLIC ${engine} ${PROJECT_SOURCE_DIR}/shaders ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(prism_fuzz_core PRIVATE PRISM_ASSET_DIR="${PRISM_ASSET_DIR}")  # (io/paths.cpp)
target_compile_definitions(prism_fuzz_core PUBLIC GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_FORCE_RADIANS GLM_ENABLE_EXPERIMENTAL)
target_compile_options(prism_fuzz_core PUBLIC -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                                              -fno-omit-frame-pointer -g)
target_link_libraries(prism_fuzz_core PUBLIC glm::glm OpenImageIO::OpenImageIO OpenEXR::OpenEXR
                                             nlohmann_json::nlohmann_json tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF)

foreach(target scene image mesh)
  add_executable(fuzz_${target} fuzz_main.cpp)
  target_link_libraries(fuzz_${target} PRIVATE prism_fuzz_core)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_compile_definitions(fuzz_${target} PRIVATE PRISM_FUZZ_TARGET=${target}
                                                      PRISM_FUZZ_SCENE_BASE="${PROJECT_SOURCE_DIR}/tests/bad/scenes")
endforeach()

# The CPU-side unit tests of the same files, on the same instrumented build (ASan, UBSan, and
# LeakSanitizer at exit), with GoogleTest's main instead of libFuzzer's: the bad-input corpus, every
# regression input in tests/fuzz-corpus/, and the scene, image, cube and environment tests.
# scripts/fuzz.sh runs them before fuzzing.
set(tests ${PROJECT_SOURCE_DIR}/tests/unit)
add_executable(fuzz_unit_tests
  ${tests}/test_bad_inputs.cpp ${tests}/test_fuzz_regressions.cpp ${tests}/test_scene.cpp ${tests}/test_image_io.cpp
  ${tests}/test_environment_io.cpp ${tests}/test_cube_exr.cpp ${tests}/test_cube_image.cpp ${tests}/test_mesh.cpp
  ${tests}/test_cube_map.cpp ${engine}/reference/prefilter_reference.cpp)
target_link_libraries(fuzz_unit_tests PRIVATE prism_fuzz_core GTest::gtest_main)
target_link_options(fuzz_unit_tests PRIVATE -fsanitize=address,undefined)
target_compile_definitions(fuzz_unit_tests PRIVATE PRISM_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data"
                                                   PRISM_BAD_DIR="${PROJECT_SOURCE_DIR}/tests/bad"
                                                   PRISM_FUZZ_CORPUS_DIR="${PROJECT_SOURCE_DIR}/tests/fuzz-corpus")
