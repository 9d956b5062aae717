// The SBL settings as flags, in one place for `nlos deconv` / `nlos reconstruct` and the scene
// evaluation, so that every program names, describes and checks them alike.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "arguments.hpp"
#include "deconv/sbl.hpp"

namespace nlos::cli {

std::vector<FlagSpec> sbl_flag_specs();
// Applies the --sbl-* flags given to `s`; throws InputError (one line) on a bad value.
void apply_sbl_flags(const Arguments& a, SblSettings& s);
// --sbl-coupling-range's value "R" or "R,L" as (bins earlier, bins later; -1: as many as earlier).
std::pair<int, int> parse_coupling_range(const std::string& text);
// --sbl-step-atoms's value: a length in the capture's bins ("4") or in picoseconds ("64ps",
// kept in bins of 16 ps and rescaled to the capture's by sbl_settings_for_bin_width).
void parse_step_atoms(const std::string& text, SblSettings& s);

}  // namespace nlos::cli
