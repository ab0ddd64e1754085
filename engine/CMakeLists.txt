# The engine, one library per layer (docs/ARCHITECTURE.md); each links only the layers below it:
#   frame     what runs each frame: the renderer, the frame plan, the clock check, the profile, the probe file
#   passes    one job each: probe render, mips, bright split, prefilter levels, irradiance, BRDF table,
#             shading, sphere map, reference renderer, tone map; the scene's GPU buffers, the environment
#   vk        Vulkan helpers            scene      scene description, meshes, BVH
#   io        image and cube files      reference  CPU double-precision ground truth
#   base      errors, host images and cubes, atomic writes, strings (and the shared headers in shaders/)
#   present   (prism::present) swapchain and presentation; windowed apps only
# tests/layering.cmake checks that no #include breaks these arrows.
function(prism_layer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(prism_${name} STATIC ${ARG_SOURCES})
  add_library(prism::${name} ALIAS prism_${name})
  target_include_directories(prism_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/shaders)
  target_compile_definitions(prism_${name} PUBLIC GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_FORCE_RADIANS GLM_ENABLE_EXPERIMENTAL)
  target_link_libraries(prism_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
endfunction()

prism_layer(base SOURCES base/atomic_file.cpp base/host_image.cpp base/strings.cpp DEPS glm::glm)
prism_layer(vk
  SOURCES vk/check.cpp vk/context.cpp vk/resources.cpp vk/shader.cpp vk/specialize.cpp vk/pipeline.cpp vk/commands.cpp vk/transfer.cpp
  DEPS prism::base Vulkan::Vulkan PRIVATE_DEPS SPIRV-Tools-opt)
target_compile_definitions(prism_vk PRIVATE PRISM_SHADER_DIR="${PRISM_SHADER_DIR}")
prism_layer(io
  SOURCES io/image_io.cpp io/image_compare.cpp io/paths.cpp io/cube_sampling.cpp io/cube_exr.cpp io/exr_header.cpp
          io/environment_io.cpp
  DEPS prism::base PRIVATE_DEPS OpenImageIO::OpenImageIO OpenEXR::OpenEXR)
target_compile_definitions(prism_io PRIVATE PRISM_ASSET_DIR="${PRISM_ASSET_DIR}")
prism_layer(scene
  SOURCES scene/scene_file.cpp scene/animation.cpp scene/containment.cpp scene/mesh.cpp scene/tangents.cpp scene/shapes.cpp scene/obj_loader.cpp
          scene/gltf_loader.cpp scene/gltf_scene.cpp scene/bvh.cpp
  DEPS prism::base PRIVATE_DEPS nlohmann_json::nlohmann_json tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF)
prism_layer(reference
  SOURCES reference/prefilter_reference.cpp reference/kernel_fit.cpp
  DEPS prism::io PRIVATE_DEPS nlohmann_json::nlohmann_json)
prism_layer(passes
  SOURCES passes/scene_gpu.cpp passes/environment.cpp passes/mip_chain.cpp passes/probe_pass.cpp passes/probe_tiles.cpp passes/shadow_grids.cpp passes/bright_split_pass.cpp
          passes/prefilter_pass.cpp passes/cube_moments.cpp passes/irradiance_pass.cpp passes/brdf_table.cpp passes/material_textures.cpp passes/shade_pass.cpp passes/sphere_lod.cpp passes/shadow_receivers.cpp passes/sky_cache.cpp passes/shadow_map_pass.cpp
          passes/tonemap_pass.cpp passes/sphere_map_pass.cpp passes/reference_pass.cpp passes/loop_budget.cpp passes/environment_sampler.cpp
  DEPS prism::vk prism::scene prism::io prism::reference)
add_dependencies(prism_passes prism_shaders)
prism_layer(frame
  SOURCES frame/renderer.cpp frame/probe_history.cpp frame/frame_plan.cpp frame/clock_check.cpp frame/profile.cpp frame/probe_file.cpp
  DEPS prism::passes PRIVATE_DEPS nlohmann_json::nlohmann_json)

# Everything headless, for the tools and the tests.
add_library(prism_engine INTERFACE)
add_library(prism::engine ALIAS prism_engine)
target_link_libraries(prism_engine INTERFACE prism::frame)

add_library(prism_present present/swapchain.cpp present/presenter.cpp)
add_library(prism::present ALIAS prism_present)
target_link_libraries(prism_present PUBLIC prism::vk)
