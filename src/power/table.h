// `ps1x pow table` as data: per (m, n) the fit, and with a profile the chain's quantized error
// with float-fit and optimized constants (uniform or per-pixel form), the per-pixel worst case
// per m, and every named design (design.h). The CLI only prints it.
#pragma once

#include <optional>
#include <vector>

#include "common/diagnostic.h"
#include "power/design.h"
#include "power/fit.h"
#include "profile/profile.h"

namespace ps1x::power {

struct TableRequest {
  std::vector<int> ms;
  std::vector<double> ns;
  std::optional<Profile> profile;  // none: fits only
  bool optimize = false;           // with a profile: the quantization-aware search too
  bool per_pixel = false;          // with a profile: the per-pixel form and the designs
};

struct TableRow {
  PowerFit fit;
  bool quantized = false;    // profile numbers below are set
  bool above_max_n = false;  // A' > 1: not encodable with the all-_x4 chain
  double float_fit_error = 0, optimized_error = 0;
  double a_prime = 0, b_prime = 0, optimized_a_prime = 0, optimized_b_prime = 0;  // uniform
  int fit_texel = -1, optimized_texel = -1;                                       // per-pixel
  double c = 0, optimized_c = 0;                                                  // per-pixel
};

struct TableWorst {  // per-pixel, per m
  int m = 0;
  double n_min = 0, n_max = 0;
  double c = 0, worst_fit = 0;
  double optimized_c = 0, worst_optimized = 0;
};

struct PowerTable {
  std::vector<TableRow> rows;
  std::vector<TableWorst> worst;
  std::vector<DesignResult> designs;  // per-pixel with a quantized profile: integer n only
};

// Rows skip n < m (m bounds the smallest usable n). T052 m not a power of two in [1, 64] with
// a profile; T053 --optimize or per-pixel without a profile; plus Fit's, OptimizeUniform's,
// OptimizePerPixel's and SearchDesign's codes.
std::optional<PowerTable> BuildPowerTable(const TableRequest& request, Diagnostics* diags);

}  // namespace ps1x::power
