# The engine library: everything a reconstruction needs on the CPU.
add_library(nlos_engine STATIC
  core/transient_cube.cpp
  core/volume.cpp
  deconv/baselines.cpp
  deconv/convolution_model.cpp
  deconv/irf_model.cpp
  deconv/photon_noise.cpp
  deconv/prior_coupling.cpp
  deconv/profile_alignment.cpp
  deconv/restoration.cpp
  deconv/restoration_fit.cpp
  deconv/temporal_gating.cpp
  deconv/banded_posterior.cpp
  deconv/decay_dictionary.cpp
  deconv/residual_smoothing.cpp
  deconv/sbl.cpp
  deconv/step_atoms.cpp
  deconv/triangular_inverse.cpp
  deconv/volume_em.cpp
  core/parallel.cpp
  io/atomic_output.cpp
  io/json_reader.cpp
  metrics/metrics.cpp
  metrics/signal_stats.cpp
  pipeline/cpu_backend.cpp
  pipeline/deconvolution_job.cpp
  pipeline/pixel_status.cpp
  pipeline/reconstruction.cpp
  pipeline/restoration_stage.cpp
  io/capture_reader.cpp
  io/file_probe.cpp
  io/fk_dataset_reader.cpp
  io/irf_reader.cpp
  io/mat_file.cpp
  io/npy.cpp
  io/png_writer.cpp
  io/zaragoza_reader.cpp
  preprocess/echo_window.cpp
  preprocess/preprocess.cpp
  recon/fft3d.cpp
  recon/fk_migration.cpp
  recon/geometry.cpp
  recon/padded_volume.cpp
  recon/light_cone_transform.cpp
  recon/light_cone_model.cpp
  recon/wiener_gcv.cpp
  recon/lct_psf.cpp
  recon/resampling_operator.cpp
  render/bitmap_font.cpp
  render/colormap.cpp
  render/plot.cpp
  render/projections.cpp
  sim/capture_simulator.cpp
  sim/confocal_forward.cpp
  sim/scene.cpp
)
target_include_directories(nlos_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(nlos_engine PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(nlos_engine
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE PkgConfig::MATIO ${HDF5_C_LIBRARIES} PNG::PNG)
