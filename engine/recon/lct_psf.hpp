// The light-cone transform's blur kernel on the padded 2M x 2N x 2N grid (algorithms.md §2.6).
//
// x, y = linspace(-1, 1, 2N), z = linspace(0, 2, 2M), slope = w / R. Each (x, y) column holds
// ones where f = |(4 slope)^2 (x^2 + y^2) - z| reaches its minimum over z. The kernel is divided
// by the sum of the column at index (N-1, N-1), then by its own L2 norm, and circularly shifted
// by N along x and y so that the apex of the cone sits at index 0.
#pragma once

#include <complex>
#include <functional>
#include <vector>

namespace nlos {

// Calls visit(z, y, x, value) for every non-zero of the kernel, in shifted grid coordinates
// (the layouts below, and the GPU's padded real layout, are written from this).
void visit_lct_psf(int n, int m, double slope, const std::function<void(int z, int y, int x, double value)>& visit);

// Returns psf[(z * 2N + y) * 2N + x].
std::vector<double> make_lct_psf(int n, int m, double slope);

// Writes the same kernel into a zeroed complex grid of that layout (no dense temporaries).
void write_lct_psf(int n, int m, double slope, std::complex<double>* grid);

}  // namespace nlos
