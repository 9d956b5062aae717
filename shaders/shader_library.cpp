#include "shader_library.hpp"

#include "fk_pad_spv.h"
#include "fk_stolt_spv.h"
#include "fk_unpad_spv.h"
#include "irf_convolve_spv.h"
#include "lct_filter_spv.h"
#include "lct_gcv_choose_spv.h"
#include "lct_gcv_sums_spv.h"
#include "lct_pad_spv.h"
#include "lct_unpad_spv.h"
#include "lct_wiener_spv.h"
#include "rl_deconvolve_spv.h"
#include "restore_facts_spv.h"
#include "restore_neighbourhood_spv.h"
#include "sbl_finish_spv.h"
#include "sbl_init_spv.h"
#include "sbl_posterior_spv.h"
#include "sbl_shared_spv.h"
#include "sbl_update_spv.h"
#include "tikhonov_deconvolve_spv.h"
#include "volume_projections_spv.h"

namespace nlos::shaders {

std::span<const std::uint32_t> spirv(Shader s) {
  switch (s) {
    case Shader::LctPad: return lct_pad_spv;
    case Shader::LctWiener: return lct_wiener_spv;
    case Shader::LctFilter: return lct_filter_spv;
    case Shader::LctGcvSums: return lct_gcv_sums_spv;
    case Shader::LctGcvChoose: return lct_gcv_choose_spv;
    case Shader::LctUnpad: return lct_unpad_spv;
    case Shader::IrfConvolve: return irf_convolve_spv;
    case Shader::FkPad: return fk_pad_spv;
    case Shader::FkStolt: return fk_stolt_spv;
    case Shader::FkUnpad: return fk_unpad_spv;
    case Shader::RestoreFacts: return restore_facts_spv;
    case Shader::RestoreNeighbourhood: return restore_neighbourhood_spv;
    case Shader::SblInit: return sbl_init_spv;
    case Shader::SblPosterior: return sbl_posterior_spv;
    case Shader::SblShared: return sbl_shared_spv;
    case Shader::SblUpdate: return sbl_update_spv;
    case Shader::SblFinish: return sbl_finish_spv;
    case Shader::RlDeconvolve: return rl_deconvolve_spv;
    case Shader::TikhonovDeconvolve: return tikhonov_deconvolve_spv;
    case Shader::VolumeProjections: return volume_projections_spv;
  }
  return {};
}

const char* name(Shader s) {
  switch (s) {
    case Shader::LctPad: return "lct_pad";
    case Shader::LctWiener: return "lct_wiener";
    case Shader::LctFilter: return "lct_filter";
    case Shader::LctGcvSums: return "lct_gcv_sums";
    case Shader::LctGcvChoose: return "lct_gcv_choose";
    case Shader::LctUnpad: return "lct_unpad";
    case Shader::IrfConvolve: return "irf_convolve";
    case Shader::FkPad: return "fk_pad";
    case Shader::FkStolt: return "fk_stolt";
    case Shader::FkUnpad: return "fk_unpad";
    case Shader::RestoreFacts: return "restore_facts";
    case Shader::RestoreNeighbourhood: return "restore_neighbourhood";
    case Shader::SblInit: return "sbl_init";
    case Shader::SblPosterior: return "sbl_posterior";
    case Shader::SblShared: return "sbl_shared";
    case Shader::SblUpdate: return "sbl_update";
    case Shader::SblFinish: return "sbl_finish";
    case Shader::RlDeconvolve: return "rl_deconvolve";
    case Shader::TikhonovDeconvolve: return "tikhonov_deconvolve";
    case Shader::VolumeProjections: return "volume_projections";
  }
  return "?";
}

}  // namespace nlos::shaders
