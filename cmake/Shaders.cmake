# prism_add_shader(TARGET <target> SOURCE <file.comp|.vert|.frag>)
# One custom command per shader: glslangValidator compiles it into ${PRISM_SHADER_DIR}/<name>.spv.
# glslang 12 cannot write depfiles, so the #include graph is scanned here (recursively) and listed
# in DEPENDS; the shader is also a configure dependency, so adding an #include re-scans.
function(_prism_scan_includes file out_var)
  set(result "")
  set(stack "${file}")
  while(stack)
    list(POP_FRONT stack current)
    file(STRINGS "${current}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"[^\"]+\"")
    get_filename_component(dir "${current}" DIRECTORY)
    foreach(line IN LISTS lines)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]+)\".*" "\\1" inc "${line}")
      set(path "${dir}/${inc}")
      if(NOT EXISTS "${path}")
        set(path "${PROJECT_SOURCE_DIR}/shaders/${inc}")
      endif()
      get_filename_component(path "${path}" ABSOLUTE)
      if(NOT path IN_LIST result)
        list(APPEND result "${path}")
        list(APPEND stack "${path}")
      endif()
    endforeach()
  endwhile()
  set(${out_var} "${result}" PARENT_SCOPE)
endfunction()

function(prism_add_shader)
  cmake_parse_arguments(ARG "" "TARGET;SOURCE" "" ${ARGN})
  get_filename_component(src "${ARG_SOURCE}" ABSOLUTE)
  get_filename_component(name "${src}" NAME)
  set(out "${PRISM_SHADER_DIR}/${name}.spv")
  _prism_scan_includes("${src}" deps)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${src}" ${deps})
  add_custom_command(
    OUTPUT "${out}"
    COMMAND "${GLSLANG_VALIDATOR}" --quiet --target-env vulkan1.3 -I${PROJECT_SOURCE_DIR}/shaders
            "${src}" -o "${out}"
    DEPENDS "${src}" ${deps}
    COMMENT "glslang ${name}"
    VERBATIM)
  target_sources(${ARG_TARGET} PRIVATE "${out}")
endfunction()
