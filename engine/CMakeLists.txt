# The engine library, in layers (docs/ARCHITECTURE.md):
#   frame/   what runs each frame, in order; headless capture
#   passes/  probe, shading and tone-mapping passes; the scene's GPU buffers
#   vk/ scene/ io/ reference/   Vulkan helpers, scene description, image files, CPU reference integrators
#   present/ (prism::present, a separate library) swapchain and presentation of a frame to a window
#            surface; windowed apps only, no windowing library (the app makes the surface)
add_library(prism_engine
  vk/check.cpp vk/context.cpp vk/resources.cpp vk/shader.cpp vk/pipeline.cpp vk/commands.cpp vk/transfer.cpp
  scene/scene.cpp scene/mesh.cpp scene/bvh.cpp
  io/image_io.cpp io/image_compare.cpp io/paths.cpp io/cube_image.cpp io/cube_exr.cpp io/environment_io.cpp
  reference/prefilter_reference.cpp reference/kernel_fit.cpp
  passes/scene_gpu.cpp passes/environment.cpp passes/mip_chain.cpp passes/probe_pass.cpp passes/prefilter_pass.cpp passes/shade_pass.cpp passes/tonemap_pass.cpp passes/sphere_map_pass.cpp passes/reference_pass.cpp
  frame/renderer.cpp frame/capture.cpp frame/bake.cpp frame/bench.cpp frame/scene_bench.cpp frame/plot.cpp frame/clock_check.cpp frame/fit_kernel.cpp frame/profile.cpp)
add_library(prism::engine ALIAS prism_engine)
target_include_directories(prism_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/shaders)
target_compile_definitions(prism_engine
  PUBLIC GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_FORCE_RADIANS GLM_ENABLE_EXPERIMENTAL
  PRIVATE PRISM_SHADER_DIR="${PRISM_SHADER_DIR}" PRISM_ASSET_DIR="${PRISM_ASSET_DIR}")
target_link_libraries(prism_engine PUBLIC Vulkan::Vulkan glm::glm PRIVATE OpenImageIO::OpenImageIO OpenEXR::OpenEXR nlohmann_json::nlohmann_json tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF)
add_dependencies(prism_engine prism_shaders)

add_library(prism_present present/swapchain.cpp present/presenter.cpp)
add_library(prism::present ALIAS prism_present)
target_link_libraries(prism_present PUBLIC prism::engine)
