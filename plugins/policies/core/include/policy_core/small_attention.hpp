// Scaled dot-product attention over many small matrices at once, with its gradient.
// libtorch's CPU bmm runs one BLAS product per matrix, each behind a select and a
// dispatch: for the executor's (batch x heads) matrices of 31 x 16 that overhead, not
// the arithmetic, is most of the attention's time, and it grows with the batch. Here
// one loop of small dense products does the whole batch.
#pragma once

#include <torch/torch.h>

namespace gambench::policy_core {

// softmax(Q Kᵀ / sqrt(d)) V for Q, K, V of shape (N, T, d), float32; returns (N, T, d).
// Differentiable in all three inputs. Threads: libtorch's intra-op pool, over N.
torch::Tensor small_batched_attention(const torch::Tensor& q, const torch::Tensor& k, const torch::Tensor& v);

}  // namespace gambench::policy_core
