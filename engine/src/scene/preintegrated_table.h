// Pre-integrated classification's table (Engel, Kraus and Ertl 2001): for every pair of front and
// back sample values, the transfer function averaged over the values between them, assuming the
// value varies linearly across the slab:
//   σ̄(f, b) = 1/(b − f) ∫_f^b σ(s) ds,   (σc)‾(f, b) = 1/(b − f) ∫_f^b σ(s) c(s) ds.
// A slab of length ℓ then has optical depth σ̄·ℓ exactly (under that assumption, whatever ℓ is,
// so perspective's longer oblique slabs need no table of their own) and emits (σc)‾/σ̄ · α:
// colour weighted by where the extinction is, without the attenuation inside the slab (second
// order in the slab's optical depth).
#pragma once

#include <vector>

#include "vkvol/transfer_function.h"

namespace vkvol {

struct PreintegratedTable {
  int size = 0;                    // entries per axis: the transfer table's, at the same values
  std::vector<glm::vec4> entries;  // ((σc)‾ rgb, σ̄); entry (front i, back j) at j·size + i
};

// The averages of the table's piecewise-linear σ and σ·c (the GPU's filtered 1D lookup), integrated
// exactly in double (σ·c is quadratic on each segment) from prefix sums, then rounded to float:
// each entry is within one float rounding of the exact average. On the diagonal the entries are the
// table's own (σ·c, σ), and bilinear filtering between them along it reproduces the 1D table's
// linear interpolation, so a slab whose two samples are equal is classified as without it.
PreintegratedTable preintegrate(const TransferTable& table);

}  // namespace vkvol
