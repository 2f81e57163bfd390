# Simulator parameters of the control benchmark (tabv::sim::SimParams; unlisted keys keep the
# simulator's defaults: ADIS16448-class IMU noise, 20 rpm rotor-speed noise, 1 ms step).
# Odometry as from a motion-capture system (the paper's experiments use NOKOV mocap).
depth: {enabled: false}
odometry:
  rate_hz: 200
  position_noise_sigma_m: 0.001
  velocity_noise_sigma_mps: 0.01
  attitude_noise_sigma_rad: 0.002
  angular_velocity_noise_sigma_radps: 0.01
