// The helpers of policy_core/training.hpp: the learning-rate schedule and the
// parameter average whose weights a checkpoint keeps.
#include <gtest/gtest.h>

#include "policy_core/training.hpp"

namespace gambench::policy_core {
namespace {

TEST(LearningRateFactor, WarmsUpLinearlyThenDecaysToTheFloor) {
  EXPECT_DOUBLE_EQ(learning_rate_factor(50, 1000, 100, 0.1), 0.5);
  EXPECT_DOUBLE_EQ(learning_rate_factor(100, 1000, 100, 0.1), 1.0);
  EXPECT_NEAR(learning_rate_factor(550, 1000, 100, 0.1), 0.55, 1e-12);  // half-way down the cosine
  EXPECT_DOUBLE_EQ(learning_rate_factor(1000, 1000, 100, 0.1), 0.1);
}

TEST(ParameterAverage, FollowsTheRampedDecay) {
  auto parameter = torch::zeros({2});
  ParameterAverage average({parameter}, 0.9);
  // Step 1 ramps the decay to 2/11; step 2 to 3/12; from step 80 it is capped at 0.9.
  parameter.fill_(1.0);
  average.update(1);
  const double after_one = 1.0 - 2.0 / 11.0;
  parameter.fill_(3.0);
  average.update(2);
  const double after_two = 0.25 * after_one + 0.75 * 3.0;
  average.copy_to_parameters();
  EXPECT_NEAR(parameter[0].item<double>(), after_two, 1e-6);
  EXPECT_NEAR(parameter[1].item<double>(), after_two, 1e-6);

  parameter.fill_(10.0);
  average.update(1000);
  average.copy_to_parameters();
  EXPECT_NEAR(parameter[0].item<double>(), 0.9 * after_two + 0.1 * 10.0, 1e-5);
}

TEST(ParameterAverage, DecayZeroKeepsTheLastStep) {
  auto parameter = torch::full({3}, 2.0);
  ParameterAverage average({parameter}, 0.0);
  parameter.fill_(5.0);
  average.update(1);
  average.copy_to_parameters();
  EXPECT_TRUE(torch::equal(parameter, torch::full({3}, 5.0)));
}

TEST(ParameterAverage, AveragesEveryParameterGroupTheOptimiserSteps) {
  auto first = torch::zeros({1}, torch::requires_grad()), second = torch::zeros({1}, torch::requires_grad());
  torch::optim::AdamW optimizer({torch::optim::OptimizerParamGroup({first}), torch::optim::OptimizerParamGroup({second})});
  ParameterAverage average(optimizer, 0.9);
  {
    torch::NoGradGuard no_grad;
    first.fill_(1.0);
    second.fill_(2.0);
  }
  average.update(1);
  average.copy_to_parameters();
  EXPECT_NEAR(first.item<double>(), 1.0 - 2.0 / 11.0, 1e-6);
  EXPECT_NEAR(second.item<double>(), 2.0 * (1.0 - 2.0 / 11.0), 1e-6);
}

TEST(ParameterAverage, LeavesTheParametersAloneUntilCopied) {
  auto parameter = torch::zeros({1});
  ParameterAverage average({parameter}, 0.99);
  parameter.fill_(4.0);
  average.update(1);
  EXPECT_EQ(parameter.item<double>(), 4.0);
}

}  // namespace
}  // namespace gambench::policy_core
