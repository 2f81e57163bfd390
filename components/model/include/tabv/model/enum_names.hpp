#pragma once
/// @file
/// How the model's enums are spelt in configuration files (trajectory files, goal files), for the
/// config loader (tabv/config/config.hpp).
#include <utility>

#include "tabv/model/dynamics.hpp"
#include "tabv/model/trajectory.hpp"

namespace tabv::config {
template <class E>
struct EnumNames;

template <>
struct EnumNames<model::Mode> {
  static constexpr std::pair<model::Mode, const char*> kValues[] = {{model::Mode::kAerial, "aerial"},
                                                                    {model::Mode::kTerrestrial, "terrestrial"}};
};

template <>
struct EnumNames<model::YawPolicy> {
  static constexpr std::pair<model::YawPolicy, const char*> kValues[] = {
      {model::YawPolicy::kAlongVelocity, "along_velocity"}, {model::YawPolicy::kConstant, "constant"}};
};

}  // namespace tabv::config
