# Compute shaders, compiled to SPIR-V at build time and embedded in the binary: each
# NAME.comp becomes a generated header holding `const uint32_t NAME_spv[]`, and
# shader_library.cpp gathers them behind one lookup. No shader file is read at run time.
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

set(NLOS_SHADERS
  lct_pad
  lct_wiener
  lct_filter
  lct_gcv_sums
  lct_gcv_choose
  lct_unpad
  irf_convolve
  fk_pad
  fk_stolt
  fk_unpad
  restore_facts
  restore_neighbourhood
  sbl_init
  sbl_posterior
  sbl_shared
  sbl_update
  sbl_finish
  rl_deconvolve
  tikhonov_deconvolve
  volume_projections
)
set(generated_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(MAKE_DIRECTORY ${generated_dir})
file(GLOB shader_includes ${CMAKE_CURRENT_SOURCE_DIR}/*.glsl)
set(headers)
foreach(name IN LISTS NLOS_SHADERS)
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/${name}.comp)
  set(out ${generated_dir}/${name}_spv.h)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.1 -I${CMAKE_CURRENT_SOURCE_DIR}
            --vn ${name}_spv -o ${out} ${src}
    DEPENDS ${src} ${shader_includes}
    COMMENT "SPIR-V ${name}.comp"
    VERBATIM)
  list(APPEND headers ${out})
endforeach()

add_library(nlos_shaders STATIC shader_library.cpp ${headers})
target_include_directories(nlos_shaders PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${generated_dir})
