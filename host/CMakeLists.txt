# host/ will hold the Vulkan context, buffers, pipelines, FFT plans and GPU stages.
# The CPU reference path in engine/ is complete on its own; nothing is built here yet.
