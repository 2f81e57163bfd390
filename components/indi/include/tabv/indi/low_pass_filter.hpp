#pragma once
/// @file
/// Second-order Butterworth low-pass filter for three channels, discretised with the bilinear
/// (Tustin) transform and the cutoff pre-warped, as INDI needs it (paper Sec. V-B: the gyro and the
/// torque from measured rotor speeds pass through the same filter so that they stay synchronous).
///
/// Continuous design: H(s) = w_c^2 / (s^2 + sqrt(2) w_c s + w_c^2), w_c = 2 pi cutoff_hz.
/// Discrete filter: H(z) = H(s) at s = (w_c / K) (1 - z^-1) / (1 + z^-1), K = tan(pi cutoff_hz /
/// sample_rate_hz). This gives H(e^{j w T}) = H_c(j w_a) exactly, with the warped frequency
/// w_a = w_c tan(w T / 2) / K: equal to w at the cutoff (where the gain is -3 dB), close to w well below
/// it, and w_a -> infinity at the Nyquist frequency (the discrete filter has a double zero there).
/// Coefficients (a0 normalised to 1), with n = 1 + sqrt(2) K + K^2:
///   b0 = b2 = K^2 / n, b1 = 2 b0, a1 = 2 (K^2 - 1) / n, a2 = (1 - sqrt(2) K + K^2) / n.
/// Realised in direct form II transposed; step() does not allocate.

#include <string>

#include <Eigen/Core>

namespace tabv::indi {

/// Biquad coefficients of H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2).
struct BiquadCoefficients {
  double b0 = 1.0;
  double b1 = 0.0;
  double b2 = 0.0;
  double a1 = 0.0;
  double a2 = 0.0;
};

/// Butterworth coefficients for cutoff_hz at sample_rate_hz. Throws std::invalid_argument unless
/// 0 < cutoff_hz < sample_rate_hz / 2 (both finite).
BiquadCoefficients butterworth_low_pass_coefficients(double cutoff_hz, double sample_rate_hz);

/// Three-channel second-order Butterworth low-pass (same coefficients on every channel).
class ButterworthLowPass3 {
 public:
  /// Throws std::invalid_argument like butterworth_low_pass_coefficients().
  ButterworthLowPass3(double cutoff_hz, double sample_rate_hz);

  /// Sets the filter to steady state at x: the output is x now and stays x while the input is x.
  void reset(const Eigen::Vector3d& x);
  /// Filters one sample; returns the new output.
  const Eigen::Vector3d& step(const Eigen::Vector3d& x);
  /// The latest output.
  const Eigen::Vector3d& output() const { return y_; }
  const BiquadCoefficients& coefficients() const { return c_; }

 private:
  BiquadCoefficients c_;
  Eigen::Vector3d s1_ = Eigen::Vector3d::Zero();  // direct form II transposed states
  Eigen::Vector3d s2_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d y_ = Eigen::Vector3d::Zero();
};

}  // namespace tabv::indi
