include(GoogleTest)

# Test kernels (tests/shaders), compiled like the engine's shaders into a directory of their own.
set(PRISM_TEST_SHADER_DIR ${CMAKE_CURRENT_BINARY_DIR}/shaders)
add_custom_target(prism_test_shaders ALL)
foreach(shader test_fill.comp test_spec.comp test_loop_budget.comp test_cube_lookup.comp test_cube_dirs.comp test_cube_write.comp test_cube_sample.comp test_numerics.comp)
  prism_add_shader(TARGET prism_test_shaders SOURCE shaders/${shader} OUTPUT_DIR ${PRISM_TEST_SHADER_DIR})
endforeach()

# The layering of docs/ARCHITECTURE.md: no #include points up a layer, no source file is over 600 lines.
add_test(NAME unit.layering COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layering.cmake)
set_tests_properties(unit.layering PROPERTIES LABELS unit)

# CPU unit tests: no Vulkan device needed.
add_executable(prism_unit_tests
  unit/test_cube_map.cpp unit/test_ggx.cpp unit/test_scene.cpp unit/test_image_io.cpp unit/test_spirv_reflect.cpp unit/test_mesh.cpp
  unit/test_cube_image.cpp unit/test_cube_exr.cpp unit/test_reference.cpp unit/test_environment_io.cpp unit/test_kernel_fit.cpp unit/test_optics.cpp unit/test_scene_geometry.cpp
  unit/test_gltf_scene.cpp unit/test_tangents.cpp unit/test_containment.cpp unit/test_environment_sampler.cpp
  unit/test_sphere_lod.cpp unit/test_probe_tiles.cpp)
target_link_libraries(prism_unit_tests PRIVATE prism::tools TinyGLTF::TinyGLTF GTest::gtest_main)
target_compile_definitions(prism_unit_tests PRIVATE PRISM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                                    PRISM_SHADER_DIR="${PRISM_SHADER_DIR}")
add_dependencies(prism_unit_tests prism_shaders)
gtest_discover_tests(prism_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Tests on the Vulkan device (lavapipe), with validation and synchronization validation.
add_executable(prism_gpu_tests
  gpu/gpu_test.cpp gpu/test_context.cpp gpu/test_compute.cpp gpu/test_graphics.cpp gpu/test_cube_sampling.cpp gpu/test_geometry.cpp
  gpu/test_prefilter.cpp gpu/test_prefilter_sampling.cpp gpu/prefilter_test_util.cpp gpu/test_bake.cpp gpu/test_profile.cpp gpu/test_shading.cpp gpu/test_update_policy.cpp gpu/test_numerics.cpp
  gpu/test_textures.cpp gpu/gltf_quad.cpp gpu/test_material_maps.cpp gpu/test_alpha.cpp gpu/test_shadows.cpp
  gpu/test_shadow_maps.cpp gpu/test_bake_accuracy.cpp gpu/test_furnace.cpp gpu/test_inside.cpp gpu/test_reference_sampling.cpp
  gpu/test_sphere_lod.cpp gpu/test_tonemap.cpp gpu/test_probe_render.cpp gpu/test_shadow_grids.cpp gpu/test_sky_cache.cpp)
target_link_libraries(prism_gpu_tests PRIVATE prism::tools GTest::gtest OpenEXR::OpenEXR nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF)
target_include_directories(prism_gpu_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(prism_gpu_tests PRIVATE PRISM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                                   PRISM_TEST_SHADER_DIR="${PRISM_TEST_SHADER_DIR}")
add_dependencies(prism_gpu_tests prism_test_shaders)
gtest_discover_tests(prism_gpu_tests PROPERTIES LABELS gpu DISCOVERY_TIMEOUT 60)

# The CLI end to end, as a user runs it.
set(PRISM_CLI_TEST ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_cli_test.sh)
foreach(case capture_png capture_exr capture_deterministic bad_scene missing_scene bad_extension no_partial_output help
             bake bake_errors bad_numbers gltf_scene dump_probe bench golden_classic golden_dynamic golden_materials golden_local golden_meshes golden_textured)
  add_test(NAME cli.${case} COMMAND bash ${PRISM_CLI_TEST} ${case} $<TARGET_FILE:prism> ${CMAKE_CURRENT_BINARY_DIR}/cli_out
                                         ${CMAKE_CURRENT_SOURCE_DIR}/data)
  set_tests_properties(cli.${case} PROPERTIES LABELS "gpu;cli")
endforeach()

# prism-view's logic without a window (keys, presets, orbit camera, title timings).
add_executable(prism_view_unit_tests unit/test_view_controls.cpp ${PROJECT_SOURCE_DIR}/apps/prism-view/controls.cpp
                                     ${PROJECT_SOURCE_DIR}/apps/prism-view/frame_stats.cpp)
target_include_directories(prism_view_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/prism-view)
target_link_libraries(prism_view_unit_tests PRIVATE prism::tools glfw GTest::gtest_main)
# Found at configure time (gtest_discover_tests cannot give a test two labels).
gtest_add_tests(TARGET prism_view_unit_tests TEST_LIST prism_view_unit_test_names)
set_tests_properties(${prism_view_unit_test_names} PROPERTIES LABELS "unit;gui")

# prism-view in a virtual X display (xvfb-run; xdotool drives resizes and keys). Skipped (77) when
# those are not installed. One Xvfb at a time: parallel `xvfb-run -a` can race for a display number.
set(PRISM_VIEW_TEST ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_view_test.sh)
foreach(case screenshot gltf no_display resize orbit keys reload_error swapchain_faults swapchain_stuck device_lost minimize)
  add_test(NAME gui.${case} COMMAND bash ${PRISM_VIEW_TEST} ${case} $<TARGET_FILE:prism-view> $<TARGET_FILE:prism>
                                        ${CMAKE_CURRENT_BINARY_DIR}/gui_out)
  set_tests_properties(gui.${case} PROPERTIES LABELS "gpu;gui" SKIP_RETURN_CODE 77 RESOURCE_LOCK xvfb TIMEOUT 600
                                              ENVIRONMENT PRISM_VK_FAULT_LIB=$<TARGET_FILE:prism_vk_fault>)
endforeach()

# Robustness (README, "What the tests cover"). The bad-input corpus tests/bad/ (cases.txt) straight
# through the loaders (BadInputs.*), and every fuzzer regression input in tests/fuzz-corpus/ replayed
# through its target (FuzzRegressions.*; fuzz/targets.cpp, also built into the libFuzzer targets).
add_executable(prism_robust_tests unit/test_bad_inputs.cpp unit/test_fuzz_regressions.cpp
                                  ${PROJECT_SOURCE_DIR}/fuzz/targets.cpp)
target_include_directories(prism_robust_tests PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
target_link_libraries(prism_robust_tests PRIVATE prism::tools GTest::gtest_main)
target_compile_definitions(prism_robust_tests PRIVATE PRISM_BAD_DIR="${CMAKE_CURRENT_SOURCE_DIR}/bad"
                                                      PRISM_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz-corpus")
gtest_discover_tests(prism_robust_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# The same corpus through `prism capture`, as a user meets it (tests/cli/run_bad_inputs.sh): one
# test per kind of input, so that CTest runs them side by side.
set(PRISM_BAD_INPUTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_bad_inputs.sh)
foreach(kind scene gltf env faces mesh)
  add_test(NAME cli.bad_inputs_${kind} COMMAND bash ${PRISM_BAD_INPUTS} $<TARGET_FILE:prism> ${CMAKE_CURRENT_BINARY_DIR}/bad_out/${kind}
                                               ${CMAKE_CURRENT_SOURCE_DIR}/bad ${kind})
  set_tests_properties(cli.bad_inputs_${kind} PROPERTIES LABELS "gpu;cli" TIMEOUT 900)
endforeach()

# Soak: thousands of validated frames of an animated scene; resident memory, live Vulkan objects and
# device memory must not grow (tests/gpu/test_soak.cpp; PRISM_SOAK_FRAMES overrides the count).
add_executable(prism_soak_test gpu/test_soak.cpp)
target_link_libraries(prism_soak_test PRIVATE prism::tools GTest::gtest_main ${CMAKE_DL_LIBS})
target_compile_definitions(prism_soak_test PRIVATE PRISM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_include_directories(prism_soak_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME soak.frames COMMAND prism_soak_test)
set_tests_properties(soak.frames PROPERTIES LABELS "gpu;soak" TIMEOUT 600)

# Runtime faults (a lost device, out of memory, an out-of-date swapchain) injected in front of the
# Vulkan loader by tests/fault/vk_fault.cpp (LD_PRELOAD, PRISM_VK_FAULT), through prism capture and
# bake (tests/cli/run_fault_test.sh) and through prism-view (gui.swapchain_*, gui.device_lost).
add_library(prism_vk_fault SHARED fault/vk_fault.cpp)
target_include_directories(prism_vk_fault PRIVATE ${Vulkan_INCLUDE_DIRS})
target_link_libraries(prism_vk_fault PRIVATE ${CMAKE_DL_LIBS})
set(PRISM_FAULT_TEST ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_fault_test.sh)
foreach(case capture_device_lost capture_out_of_memory bake_device_lost)
  add_test(NAME cli.fault_${case} COMMAND bash ${PRISM_FAULT_TEST} ${case} $<TARGET_FILE:prism> $<TARGET_FILE:prism_vk_fault>
                                              ${CMAKE_CURRENT_BINARY_DIR}/fault_out ${CMAKE_CURRENT_SOURCE_DIR}/data)
  set_tests_properties(cli.fault_${case} PROPERTIES LABELS "gpu;cli" TIMEOUT 600)
endforeach()
