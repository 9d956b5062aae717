// SBL with step atoms (SblSettings::step_atom_bins): every atom of the sparse prior is a step
// that decays, a causal exponential of a few bins' e-folding, instead of a spike.
//
// Why. A wall point sees an extended surface's nearest point first and its farther parts
// after, so the truth of every return rises at once and then decays. Behind a broad IRF a
// prior sparse in spikes rebuilds each return as lumps at the centre of the light they stand
// for, after the onset: every restoration peaks late there (the flat E behind gauss:500: SBL
// +4.6 bins on average, README). A decay of 64 ps (4 bins at 16 ps) lies far below such an
// IRF's resolution (31 bins at half maximum), so the data cannot tell it from a spike; what
// the prior then assumes decides where the light of a return sits, and a step-and-decay puts
// it where the physics does: at and after the onset, never before it.
//
// How. tau = K A w with A the convolution by the atom a and w sparse: SBL is run unchanged on
// the kernel h * a (the IRF convolved with the atom, same time zero), so the banded posterior,
// the coupled prior and the device's kernels serve it as they serve spikes (at about their
// cost behind a broad IRF; behind a narrow one the atom's taps widen the band), and the
// restored window is synthesised as y = a * w before the restoring beam and the residual
// tau - K y (residual_smoothing.hpp). Unlike the decay atoms beside the spikes
// (decay_dictionary.hpp: twice the columns, 8-14 times the time, CPU only) there is one kind
// of column.
#pragma once

#include <limits>
#include <vector>

#include "deconv/irf_model.hpp"

namespace nlos {

// A causal exponential of decay_bins bins' e-folding, exp(-k / decay_bins) for k = 0 ..
// ceil(6 decay_bins - 1e-3) - 1 (exp(-6) = 0.25 %: the rest of the tail is below what any
// count resolves; the 1e-3 keeps a length rescaled to the bin width, whose 6 x might land a
// rounding error above a whole number, at the same count in double here and in float in
// sbl_finish), at most max_taps long (the decay atoms cap it at their window), normalised to
// unit sum so that a unit of coefficient is a unit of counts, as a spike's. Shared with the
// decay atoms. Throws InputError unless decay_bins > 0 and finite.
std::vector<double> causal_decay_taps(double decay_bins, int max_taps = std::numeric_limits<int>::max());

// The IRF the step atoms' SBL fits with: irf.h convolved with the atom, time zero at the same
// bin; the FWHM stays the IRF's (the noise model, the residual's and the beam's widths are the
// instrument's, not the atom's).
PreparedIrf irf_convolved_with_atom(const PreparedIrf& irf, const std::vector<double>& atom);

// y[0 .. t) = atom * y, in place, causal: each bin's value spread over the atom's taps after it,
// what falls past the window's end dropped (as the model's forward convolution drops it).
void synthesise_steps(const std::vector<double>& atom, double* y, int t);

}  // namespace nlos
