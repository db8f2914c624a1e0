#pragma once
/// \file Wall time of fibres::decompose on one muscle of a model at N fibres × M segments,
/// with the harmonic field's share (the attachment vertices, the Laplacian's assembly and
/// LDLᵀ factorisation, and the solve, timed alone through the public API).
#include <model/patient_model.hpp>

#include <string>

namespace bench {

/// One decomposition to time.
struct DecompositionCase {
  std::string muscle;    ///< a muscle of the model
  int fibres = 100;      ///< N
  int segments = 15;     ///< M
  int repetitions = 11;  ///< timed runs (after one untimed warm-up run)
  double target_ms = 0;  ///< the issue's target for the median, or 0 for none
};

/// Emits two JSON lines: decompose_ms, the median one-off decompose() time of `c` (ms) with its
/// min and max, the field's figures and the decomposition's own counts; and
/// decompose_warm_ms, the median decompose(basis, options) time with the basis built
/// beforehand, and the basis's build time. `input` names the model.
/// \throws std::invalid_argument when the model has no such muscle; what decompose() throws.
void run_decomposition_bench(const msk::model::PatientModel& model, const std::string& input,
                             const DecompositionCase& c);

}  // namespace bench
