# The Vulkan host library: context and device choice, RAII buffers, kernels and descriptor
# sets, command recording with barriers and timestamps, VkFFT plans. The GPU stages built on
# it live in engine/gpu.
find_package(Vulkan REQUIRED)
find_package(Threads REQUIRED)            # before glslang: its config needs Threads::Threads
find_package(glslang CONFIG REQUIRED)

include(${PROJECT_SOURCE_DIR}/cmake/PatchVkFFT.cmake)
set(vkfft_dir ${CMAKE_CURRENT_BINARY_DIR}/vkfft_patched)
file(MAKE_DIRECTORY ${vkfft_dir})
nlos_patch_vkfft(${vkfft_dir})

add_library(nlos_host STATIC
  buffer.cpp
  commands.cpp
  context.cpp
  fft_plan.cpp
  pipeline.cpp
  split_buffer.cpp
  vk_error.cpp
  stages/gpu_backend.cpp
  stages/gpu_fk.cpp
  stages/gpu_irf_convolution.cpp
  stages/gpu_lct.cpp
  stages/gpu_projections.cpp
  stages/gpu_restoration.cpp
  stages/kernels.cpp
)
target_include_directories(nlos_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(nlos_host BEFORE PRIVATE ${vkfft_dir})
target_link_libraries(nlos_host
  PUBLIC Vulkan::Vulkan nlos_engine nlos_shaders
  PRIVATE glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits Threads::Threads)
# vkFFT.h is third-party code with many unused variables; keep our warnings for our code.
set_source_files_properties(fft_plan.cpp PROPERTIES COMPILE_OPTIONS "-w")
