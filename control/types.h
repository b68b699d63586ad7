// Common types of the control library: dynamic-size Eigen matrices and the one
// exception type for design problems a user can act on (an uncontrollable pair, a
// delay outside its interval, a solver that found no stabilizing solution).
#pragma once

#include <Eigen/Dense>
#include <stdexcept>
#include <string>

#include "engine/core/error.h"

namespace twin::control {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;
using MatrixRef = Eigen::Ref<const Matrix>;
using VectorRef = Eigen::Ref<const Vector>;

class DesignError : public core::UserError {
 public:
  // which part of a design specification the problem lies in, for error locations
  enum class Part { kPlant, kSampling, kController, kBaseline, kAnalysis };
  explicit DesignError(const std::string& what, Part part = Part::kController) : core::UserError(what), part_(part) {}
  Part part() const { return part_; }

 private:
  Part part_;
};

}  // namespace twin::control
