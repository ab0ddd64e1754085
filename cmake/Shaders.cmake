# prism_add_shader(TARGET <target> SOURCE <file.comp|.vert|.frag> [OUTPUT_DIR <dir>])
# One custom command per shader: glslangValidator compiles it into <dir>/<name>.spv (default
# ${PRISM_SHADER_DIR}) and writes a depfile of the headers it included (--depfile), which the build
# tool reads (CMake's DEPFILE): editing a header rebuilds exactly the shaders that include it, and
# editing a shader never re-runs CMake.
function(prism_add_shader)
  cmake_parse_arguments(ARG "" "TARGET;SOURCE;OUTPUT_DIR" "" ${ARGN})
  get_filename_component(src "${ARG_SOURCE}" ABSOLUTE)
  get_filename_component(name "${src}" NAME)
  set(dir "${PRISM_SHADER_DIR}")
  if(ARG_OUTPUT_DIR)
    set(dir "${ARG_OUTPUT_DIR}")
  endif()
  set(out "${dir}/${name}.spv")
  add_custom_command(
    OUTPUT "${out}"
    COMMAND ${CMAKE_COMMAND} -E make_directory "${dir}"
    COMMAND "${GLSLANG_VALIDATOR}" --quiet --target-env vulkan1.3 -I${PROJECT_SOURCE_DIR}/shaders
            "${src}" -o "${out}" --depfile "${out}.d"
    MAIN_DEPENDENCY "${src}"
    DEPFILE "${out}.d"
    COMMENT "glslang ${name}"
    VERBATIM)
  target_sources(${ARG_TARGET} PRIVATE "${out}")
endfunction()
