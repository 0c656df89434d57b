#pragma once
// Velocities and accelerations from sampled positions (data with only t, q and
// tau): Savitzky-Golay differentiation, the derivatives at each sample of a
// least-squares polynomial of degree `order` fitted to the 2 half_window + 1
// samples around it (zero phase: the window is symmetric; at the ends the
// window is shifted inwards and the polynomial evaluated off centre). It is
// exact for polynomials of degree <= order; for a smooth q the error of the
// k-th derivative is at most max|q^(order+1)| / (order+1)! * sum_i |c_i| |t_i - t|^(order+1),
// c_i the weights (savitzkyGolayWeights / dt^k). The window is the filter's
// cutoff: longer windows suppress more noise and bend more signal.
#include <vector>

#include "modyn/calibration/dynamic_identification.hpp"

namespace modyn {

struct SavitzkyGolayOptions {
  int half_window = 10;  // samples each side
  int order = 4;         // polynomial degree (>= 2 for accelerations)
};

// Weights w_i (i = 0 .. 2 half_window) of the `derivative`-th derivative at
// window position `at` (0 .. 2 half_window; half_window: the centre), for a
// unit sample step: d^k q / dt^k ~ sum_i w_i q_i / dt^k.
VectorX savitzkyGolayWeights(int half_window, int order, int derivative, int at);

// v and a (rows as q: one per sample, columns per coordinate) of positions q
// sampled at times t (uniform step; checked). Throws ArgumentError for too few
// samples, a non-uniform or non-increasing t, or bad options.
void differentiatePositions(const std::vector<double>& t, const MatrixX& q,
                            const SavitzkyGolayOptions& options, MatrixX& v, MatrixX& a);

// Torque samples from t, q (rows) and tau (rows) with v and a differentiated.
std::vector<TorqueSample> samplesFromPositions(const std::vector<double>& t, const MatrixX& q,
                                               const MatrixX& tau,
                                               const SavitzkyGolayOptions& options = {});

}  // namespace modyn
