cmake_minimum_required(VERSION 3.25)
project(prism VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PRISM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(PRISM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers)
# libFuzzer targets in fuzz/ (clang): scripts/fuzz.sh configures build-fuzz/ with this on.
option(PRISM_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)

find_package(Vulkan REQUIRED)
find_package(glm REQUIRED)
find_package(OpenImageIO REQUIRED)
# Debian 12's OpenImageIO config lists /usr/include/opencv4 (from an optional dependency that is
# not installed): keep only the include directories that exist.
foreach(oiio_target OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util)
  if(TARGET ${oiio_target})
    get_target_property(dirs ${oiio_target} INTERFACE_INCLUDE_DIRECTORIES)
    if(dirs)
      set(kept "")
      foreach(dir IN LISTS dirs)
        if(EXISTS "${dir}" OR dir MATCHES "^\\$<")
          list(APPEND kept "${dir}")
        endif()
      endforeach()
      set_target_properties(${oiio_target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${kept}")
    endif()
  endif()
endforeach()
find_package(OpenEXR REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(GTest REQUIRED)
find_package(glfw3 3.3 REQUIRED)  # prism-view only (the engine is headless)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

include(cmake/Shaders.cmake)

# Where the engine looks for its SPIR-V and assets, compiled in as absolute paths; both can be
# overridden at run time with PRISM_SHADER_DIR / PRISM_ASSET_DIR. Never relative to the cwd.
set(PRISM_SHADER_DIR ${CMAKE_BINARY_DIR}/shaders)
set(PRISM_ASSET_DIR ${CMAKE_SOURCE_DIR}/assets)

add_subdirectory(shaders)
add_subdirectory(engine)
add_subdirectory(tools)
add_subdirectory(apps)

enable_testing()
add_subdirectory(tests)
if(PRISM_FUZZ)
  add_subdirectory(fuzz)
endif()
