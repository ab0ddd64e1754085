add_custom_target(prism_shaders ALL)
foreach(shader probe_render.comp mip_downsample.comp tonemap.comp sky.vert sky.frag shade.vert shade.frag
               prefilter.comp sh_project.comp brdf_lut.comp sphere_map.comp reference.comp clock_probe.comp test_fill.comp test_cube_lookup.comp test_cube_dirs.comp test_cube_write.comp test_cube_sample.comp test_numerics.comp bright_split.comp)
  prism_add_shader(TARGET prism_shaders SOURCE ${shader})
endforeach()
