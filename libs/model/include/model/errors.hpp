#pragma once
/// \file The error a model part or model source raises when it cannot become part of a model.
#include <stdexcept>

namespace msk::model {

/// A part that cannot become part of a model (inconsistent arrays, bad indices, NaN, a name
/// that refers to nothing, a feature the model cannot hold). The message names the part.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace msk::model
