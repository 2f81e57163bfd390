// One INDI step (set_command every 5th update, as at 200 Hz NMPC / 1 kHz IMU) with varying inputs.
#include <benchmark/benchmark.h>

#include <cmath>

#include "tabv/indi/indi.hpp"
#include "tabv/indi/low_pass_filter.hpp"

namespace {

void BM_IndiUpdate(benchmark::State& state) {
  const tabv::model::VehicleParams vehicle;
  tabv::indi::IndiParams params;
  params.enabled = state.range(0) != 0;
  tabv::indi::Indi indi(vehicle, params);
  tabv::indi::IndiCommand command;
  command.thrust_N = vehicle.hover_thrust_N();
  command.mode = tabv::model::Mode::kAerial;
  tabv::indi::IndiMeasurement m;
  tabv::indi::IndiOutput out;
  const double hover_rpm = vehicle.rotor_speed_from_thrust_rpm(vehicle.hover_thrust_N() / 4.0);
  long k = 0;
  for (auto _ : state) {
    const double t = 0.001 * static_cast<double>(k);
    const double s = std::sin(3.0 * t);
    if (k % 5 == 0) {
      command.torque_B_Nm = Eigen::Vector3d(0.01 * s, -0.01 * s, 0.002 * s);
      command.alpha_B_radps2 = Eigen::Vector3d(2.0 * s, -3.0 * s, 0.3 * s);
      indi.set_command(command, t);
    }
    m.t_s = t;
    m.gyro_B_radps = Eigen::Vector3d(0.1 * s, 0.2 * s, -0.05 * s);
    for (int i = 0; i < 4; ++i) m.rotor_speed_rpm[static_cast<std::size_t>(i)] = hover_rpm + 100.0 * i * s;
    m.rotor_speed_stamp_s = t;
    indi.update(m, &out);
    benchmark::DoNotOptimize(out);
    ++k;
  }
}
BENCHMARK(BM_IndiUpdate)->Arg(1)->Arg(0)->ArgName("enabled");

void BM_ButterworthStep(benchmark::State& state) {
  tabv::indi::ButterworthLowPass3 filter(20.0, 1000.0);
  filter.reset(Eigen::Vector3d::Zero());
  Eigen::Vector3d x(0.1, 0.2, 0.3);
  for (auto _ : state) {
    x[0] = -x[0];
    benchmark::DoNotOptimize(filter.step(x));
  }
}
BENCHMARK(BM_ButterworthStep);

}  // namespace

BENCHMARK_MAIN();
