# The CLI's jobs (apps/prism): capture, bake, bench (prefilter and scene sweeps, their plots),
# fit-kernel, and the command-line checks they share. Linked by the CLI and the tests.
add_library(prism_tools STATIC capture.cpp bake.cpp bench.cpp bench_run.cpp scene_bench.cpp object_bench.cpp floor_bench.cpp slicing_bench.cpp startup_bench.cpp plot.cpp fit_kernel.cpp scene_input.cpp)
add_library(prism::tools ALIAS prism_tools)
target_include_directories(prism_tools PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(prism_tools PUBLIC prism::engine CLI11::CLI11 PRIVATE nlohmann_json::nlohmann_json)
