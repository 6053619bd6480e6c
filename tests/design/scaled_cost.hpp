#pragma once
// tests/design/scaled_cost.hpp — for the GradientChecker tests (lens_design_test.cpp,
// wavefront_residual_test.cpp): Ridders' steps are relative to the parameter, so each variable is
// checked as x = scale·y with every y of order 1.
#include <ceres/cost_function.h>

#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

namespace snell::testing {

/// One parameter block x = scale·y: evaluates `inner` (owned) at x, the Jacobian with respect to y.
class ScaledCost final : public ceres::CostFunction {
 public:
  ScaledCost(ceres::CostFunction* inner, std::vector<double> scale)
      : inner_(inner), scale_(std::move(scale)) {
    mutable_parameter_block_sizes()->push_back(static_cast<int>(scale_.size()));
    set_num_residuals(inner_->num_residuals());
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    std::vector<double> x(scale_.size());
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = scale_[i] * parameters[0][i];
    const double* inner_parameters[] = {x.data()};
    if (!inner_->Evaluate(inner_parameters, residuals, jacobians)) return false;
    if (jacobians != nullptr && jacobians[0] != nullptr)
      for (int r = 0; r < num_residuals(); ++r)
        for (std::size_t i = 0; i < x.size(); ++i) jacobians[0][r * x.size() + i] *= scale_[i];
    return true;
  }

 private:
  std::unique_ptr<ceres::CostFunction> inner_;
  std::vector<double> scale_;
};

}  // namespace snell::testing
