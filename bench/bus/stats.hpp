#pragma once
/// \file Order statistics of latency samples.
#include <vector>

namespace bench {

/// The median of `values` (mean of the two middle values for an even count); NaN if empty.
double median(std::vector<double> values);

/// The q-quantile (0 < q <= 1) by the nearest-rank method: the smallest value with at least
/// q * n values at or below it. NaN if empty.
double quantile(std::vector<double> values, double q);

}  // namespace bench
