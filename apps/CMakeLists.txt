add_executable(prism prism/main.cpp)
target_link_libraries(prism PRIVATE prism::tools)

# The interactive viewer (GLFW window); the only target that needs a windowing library.
add_executable(prism-view prism-view/main.cpp prism-view/viewer.cpp prism-view/window.cpp prism-view/controls.cpp
                          prism-view/frame_stats.cpp prism-view/shader_reload.cpp)
target_link_libraries(prism-view PRIVATE prism::tools prism::present glfw)
# Hot reload (R) compiles the source tree's shaders with the build's glslangValidator.
target_compile_definitions(prism-view PRIVATE PRISM_SHADER_SOURCE_DIR="${PROJECT_SOURCE_DIR}/shaders"
                                              PRISM_GLSLANG="${GLSLANG_VALIDATOR}")
