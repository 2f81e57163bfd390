// The Butterworth low-pass against the analytic response of its continuous design. The discrete
// response is measured by filtering sinusoids (not read from the coefficients).
#include "tabv/indi/low_pass_filter.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <stdexcept>

#include <gtest/gtest.h>

namespace tabv::indi {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Continuous second-order Butterworth H(j w) = wc^2 / (wc^2 - w^2 + j sqrt(2) wc w).
std::complex<double> ContinuousResponse(double f_hz, double cutoff_hz) {
  const double wc = 2.0 * kPi * cutoff_hz;
  const double w = 2.0 * kPi * f_hz;
  return wc * wc / std::complex<double>(wc * wc - w * w, std::sqrt(2.0) * wc * w);
}

// Measured response at an integer frequency: filter sin(2 pi f t) for 1 s of settling, then project
// the output of the next whole second (an integer number of periods) onto sin and cos.
std::complex<double> MeasuredResponse(double f_hz, double cutoff_hz, double rate_hz, int channel) {
  ButterworthLowPass3 filter(cutoff_hz, rate_hz);
  filter.reset(Eigen::Vector3d::Zero());
  const int n = static_cast<int>(rate_hz);
  double s = 0.0;
  double c = 0.0;
  for (int k = 0; k < 2 * n; ++k) {
    const double phase = 2.0 * kPi * f_hz * k / rate_hz;
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    x[channel] = std::sin(phase);
    const double y = filter.step(x)[channel];
    if (k >= n) {
      s += y * std::sin(phase);
      c += y * std::cos(phase);
    }
  }
  // y = A sin(phase + phi) = A cos(phi) sin + A sin(phi) cos.
  return {2.0 * s / n, 2.0 * c / n};
}

double Db(std::complex<double> h) { return 20.0 * std::log10(std::abs(h)); }
double PhaseDeg(std::complex<double> h) { return std::arg(h) * 180.0 / kPi; }
double PhaseDiffDeg(std::complex<double> a, std::complex<double> b) { return PhaseDeg(a / b); }

struct Design {
  double cutoff_hz;
  double rate_hz;
};

class FilterResponse : public ::testing::TestWithParam<Design> {};

// Bilinear transform identity: H_d(e^{jwT}) = H_c(j w_a), w_a = wc tan(wT/2) / tan(wc T/2).
TEST_P(FilterResponse, EqualsContinuousDesignAtWarpedFrequency) {
  const Design d = GetParam();
  for (double f : {1.0, 5.0, 10.0, 20.0, 35.0, 60.0, 100.0, 150.0, 250.0, 400.0}) {
    if (f >= 0.5 * d.rate_hz) continue;
    const double f_warped = d.cutoff_hz * std::tan(kPi * f / d.rate_hz) / std::tan(kPi * d.cutoff_hz / d.rate_hz);
    const auto measured = MeasuredResponse(f, d.cutoff_hz, d.rate_hz, 1);
    const auto reference = ContinuousResponse(f_warped, d.cutoff_hz);
    EXPECT_NEAR(Db(measured), Db(reference), 0.01) << "f = " << f << " Hz";
    EXPECT_NEAR(PhaseDiffDeg(measured, reference), 0.0, 0.05) << "f = " << f << " Hz";
  }
}

// Against the unwarped continuous design, for the INDI designs (cutoff <= 2 % of the sample rate):
// within 0.5 dB up to 2.5 x the cutoff, and within 2 deg and a complex error below 1 % of the input
// amplitude up to 0.3 x Nyquist (there the warping shows as a dB difference on an output that is
// already attenuated by more than 30 dB). Prints the margins.
class FilterResponseLowCutoff : public ::testing::TestWithParam<Design> {};

TEST_P(FilterResponseLowCutoff, MatchesContinuousDesign) {
  const Design d = GetParam();
  double max_db = 0.0, max_deg = 0.0, max_complex = 0.0;
  for (double f = 1.0; f <= 0.15 * d.rate_hz; f += 1.0) {
    const auto measured = MeasuredResponse(f, d.cutoff_hz, d.rate_hz, 2);
    const auto reference = ContinuousResponse(f, d.cutoff_hz);
    if (f <= 2.5 * d.cutoff_hz) max_db = std::max(max_db, std::abs(Db(measured) - Db(reference)));
    max_deg = std::max(max_deg, std::abs(PhaseDiffDeg(measured, reference)));
    max_complex = std::max(max_complex, std::abs(measured - reference));
  }
  std::printf("cutoff %.0f Hz at %.0f Hz: max %.3f dB (f <= %.0f Hz); %.3f deg, complex %.4f (f <= %.0f Hz)\n",
              d.cutoff_hz, d.rate_hz, max_db, 2.5 * d.cutoff_hz, max_deg, max_complex, 0.15 * d.rate_hz);
  EXPECT_LT(max_db, 0.5);
  EXPECT_LT(max_deg, 2.0);
  EXPECT_LT(max_complex, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Designs, FilterResponseLowCutoff,
                         ::testing::Values(Design{12.0, 1000.0}, Design{20.0, 1000.0}, Design{8.0, 1000.0},
                                           Design{10.0, 500.0}));

// Design point of every design: -3.01 dB and -90 deg at the cutoff.
TEST_P(FilterResponse, CutoffIsTheMinus3dBPoint) {
  const Design d = GetParam();
  const auto at_cutoff = MeasuredResponse(d.cutoff_hz, d.cutoff_hz, d.rate_hz, 0);
  EXPECT_NEAR(Db(at_cutoff), -10.0 * std::log10(2.0), 1e-3);
  EXPECT_NEAR(PhaseDeg(at_cutoff), -90.0, 0.05);
}

INSTANTIATE_TEST_SUITE_P(Designs, FilterResponse,
                         ::testing::Values(Design{20.0, 1000.0}, Design{8.0, 1000.0}, Design{30.0, 500.0},
                                           Design{50.0, 1000.0}));

TEST(ButterworthLowPass3, StepResponseHasButterworthOvershootAndUnitDcGain) {
  // Continuous second-order step with zeta = 1/sqrt(2): overshoot exp(-pi) = 4.32 % at
  // t_peak = pi / (wc sqrt(1 - zeta^2)) = sqrt(2) pi / wc.
  const double cutoff_hz = 20.0;
  const double rate_hz = 1000.0;
  ButterworthLowPass3 filter(cutoff_hz, rate_hz);
  filter.reset(Eigen::Vector3d::Zero());
  const Eigen::Vector3d step(1.0, -2.0, 0.5);
  double peak = 0.0;
  double t_peak = 0.0;
  Eigen::Vector3d y;
  for (int k = 1; k <= 2000; ++k) {
    y = filter.step(step);
    if (y[0] > peak) {
      peak = y[0];
      t_peak = k / rate_hz;
    }
  }
  EXPECT_NEAR(peak - 1.0, std::exp(-kPi), 2e-3);
  EXPECT_NEAR(t_peak, std::sqrt(2.0) * kPi / (2.0 * kPi * cutoff_hz), 2e-3);
  EXPECT_NEAR((y - step).norm(), 0.0, 1e-9);
}

TEST(ButterworthLowPass3, ResetIsASteadyState) {
  ButterworthLowPass3 filter(20.0, 1000.0);
  const Eigen::Vector3d x(0.3, -1.7, 12.0);
  filter.reset(x);
  EXPECT_EQ(filter.output(), x);
  for (int k = 0; k < 100; ++k) {
    const Eigen::Vector3d y = filter.step(x);
    ASSERT_NEAR((y - x).norm(), 0.0, 1e-12) << "step " << k;
  }
}

TEST(ButterworthLowPass3, RejectsCutoffOutsideTheNyquistBand) {
  EXPECT_THROW(ButterworthLowPass3(500.0, 1000.0), std::invalid_argument);
  EXPECT_THROW(ButterworthLowPass3(0.0, 1000.0), std::invalid_argument);
  EXPECT_THROW(ButterworthLowPass3(-1.0, 1000.0), std::invalid_argument);
  EXPECT_THROW(ButterworthLowPass3(std::nan(""), 1000.0), std::invalid_argument);
  EXPECT_THROW(ButterworthLowPass3(20.0, 0.0), std::invalid_argument);
  try {
    ButterworthLowPass3(600.0, 1000.0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cutoff 600 Hz"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tabv::indi
