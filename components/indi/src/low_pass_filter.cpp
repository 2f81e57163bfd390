// Second-order Butterworth low-pass by the bilinear transform with pre-warped cutoff (see the header).
#include "tabv/indi/low_pass_filter.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tabv::indi {

BiquadCoefficients butterworth_low_pass_coefficients(double cutoff_hz, double sample_rate_hz) {
  if (!std::isfinite(sample_rate_hz) || sample_rate_hz <= 0.0 || !std::isfinite(cutoff_hz) || cutoff_hz <= 0.0 ||
      cutoff_hz >= 0.5 * sample_rate_hz) {
    std::ostringstream s;
    s << "Butterworth low-pass: cutoff " << cutoff_hz << " Hz must lie in (0, " << 0.5 * sample_rate_hz
      << ") Hz, below the Nyquist frequency of the sample rate " << sample_rate_hz << " Hz";
    throw std::invalid_argument(s.str());
  }
  const double kPi = 3.14159265358979323846;
  const double kSqrt2 = 1.41421356237309504880;
  const double k = std::tan(kPi * cutoff_hz / sample_rate_hz);
  const double k2 = k * k;
  const double n = 1.0 + kSqrt2 * k + k2;
  BiquadCoefficients c;
  c.b0 = k2 / n;
  c.b1 = 2.0 * c.b0;
  c.b2 = c.b0;
  c.a1 = 2.0 * (k2 - 1.0) / n;
  c.a2 = (1.0 - kSqrt2 * k + k2) / n;
  return c;
}

ButterworthLowPass3::ButterworthLowPass3(double cutoff_hz, double sample_rate_hz)
    : c_(butterworth_low_pass_coefficients(cutoff_hz, sample_rate_hz)) {}

void ButterworthLowPass3::reset(const Eigen::Vector3d& x) {
  // Steady state y = x of the transposed form: s2 = (b2 - a2) x, s1 = (b1 - a1) x + s2.
  y_ = x;
  s2_ = (c_.b2 - c_.a2) * x;
  s1_ = (c_.b1 - c_.a1) * x + s2_;
}

const Eigen::Vector3d& ButterworthLowPass3::step(const Eigen::Vector3d& x) {
  y_ = c_.b0 * x + s1_;
  s1_ = c_.b1 * x - c_.a1 * y_ + s2_;
  s2_ = c_.b2 * x - c_.a2 * y_;
  return y_;
}

}  // namespace tabv::indi
