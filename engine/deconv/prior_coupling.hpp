// The coupled prior of SBL (SblSettings::coupling): each bin's next prior variance is drawn
// from the freshly updated variances of the bins around it, so a surface that returns light
// over a run of bins is kept as a run instead of being thinned into isolated spikes.
//
// With C the row-normalised coupling matrix (1 on the diagonal, `beta` on the `earlier` bins
// before and the `later` bins after, every row divided by 1 + (earlier + later) beta):
// - Variances (the default): gamma = C fresh, an arithmetic mean. A bin beside the active
//   set inherits part of its neighbours' variance and may rejoin it.
// - Precisions: alpha = 1 / (C^T fresh), then gamma = 1 / (C alpha), a harmonic mean. This
//   is the fixed point of EM on the pattern-coupled prior written as a model, where a bin's
//   precision is its neighbourhood's mean precision; Jensen's bound on the log of that mean
//   gives the two steps. A bin keeps a variance only where every bin it shares with has one,
//   so runs keep their extent without spreading past it: narrower returns, and on tilted
//   surfaces the onset stays the tallest part of the run (README: item 12 of Transient
//   restoration). No infinity is formed: a bin with no support is marked instead.
// - Certainty: per bin, the harmonic mean weighted by how well the posterior determines the
//   bin, the arithmetic mean by the rest: gamma_i = w_i H_i + (1 - w_i) A_i, with w_i the
//   bin's 1 - Sigma_ii / gamma_i (MacKay's well-determinedness) over the window's largest.
//   Where a return stands well above its noise (the onset of a bright surface) the harmonic
//   mean keeps the run from spreading; where the fresh variances are mostly posterior
//   uncertainty (dim or far returns, few photons) one noisy bin would let the harmonic mean
//   veto its neighbours and narrow the return below the truth's, so the arithmetic mean
//   decides there (README: item 13 of Transient restoration). `certainty_power` p sharpens
//   the weight to (certainty_i / largest)^p (SblSettings::certainty_power).
#pragma once

#include <string>

namespace nlos {

enum class CouplingAverage { Variances, Precisions, Certainty };

CouplingAverage parse_coupling_average(const std::string& name);
const char* coupling_average_name(CouplingAverage a);

struct CouplingShape {
  double beta = 0;      // weight of each coupled neighbour (the bin itself weighs 1)
  int earlier = 0;      // neighbours before a bin
  int later = 0;        // neighbours after it
  int stride = 1;       // from one column to the same kind of column at the next bin (decay atoms: 2)
};

// gamma[i] for i < n from fresh[i] (0 where a column was pruned); `work` holds n doubles.
// `certainty` (n entries, in [0, 1], 0 where pruned) is read by CouplingAverage::Certainty
// only, which needs it, with `certainty_power`.
void couple_prior(const double* fresh, int n, const CouplingShape& shape, CouplingAverage average,
                  double* work, double* gamma, const double* certainty = nullptr, double certainty_power = 1);

}  // namespace nlos
