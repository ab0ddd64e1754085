# The engine's shaders (tests/shaders holds the test kernels).
add_custom_target(prism_shaders ALL)
foreach(shader probe_render.comp probe_render_uniform.comp mip_downsample.comp tonemap.comp sky.vert sky.frag shade.vert shade.frag shade_map.frag shade_uniform.frag shade_map_uniform.frag shadow.vert shadow.frag
               prefilter.comp cube_moments.comp cube_cells.comp bright_split.comp sh_project.comp sh_cells.comp brdf_lut.comp sphere_map.comp reference.comp clock_probe.comp floor.comp)
  prism_add_shader(TARGET prism_shaders SOURCE ${shader})
endforeach()
