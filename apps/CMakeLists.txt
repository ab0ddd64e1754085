add_executable(prism prism/main.cpp)
target_link_libraries(prism PRIVATE prism::engine CLI11::CLI11)
