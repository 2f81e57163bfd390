#include "tabv/mission/trajectory_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace tabv::mission {

namespace {
struct Reader {
  std::string name;
  [[noreturn]] void fail(const YAML::Node& n, const std::string& what) const {
    throw std::runtime_error(name + ":" + std::to_string(n.Mark().line + 1) + ": " + what);
  }
  void keys(const YAML::Node& map, const std::set<std::string>& allowed, const std::string& what) const {
    if (!map.IsMap()) fail(map, what + " must be a map");
    for (const auto& kv : map) {
      if (allowed.count(kv.first.Scalar()) == 0) fail(kv.first, "unknown key '" + kv.first.Scalar() + "' in " + what);
    }
  }
  double number(const YAML::Node& n, const std::string& key) const {
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, "key '" + key + "' must be a number");
    }
    if (!std::isfinite(v)) fail(n, "key '" + key + "' must be finite");
    return v;
  }
};
}  // namespace

TrajectoryFile parse_trajectory_yaml(const std::string& text, const std::string& name) {
  Reader r{name};
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(name + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  r.keys(root, {"yaw_policy", "yaw_rad", "pieces"}, "the trajectory file");
  TrajectoryFile out;
  if (root["yaw_policy"]) {
    const std::string p = root["yaw_policy"].Scalar();
    if (p == "along_velocity") {
      out.yaw_policy = model::YawPolicy::kAlongVelocity;
    } else if (p == "constant") {
      out.yaw_policy = model::YawPolicy::kConstant;
    } else {
      r.fail(root["yaw_policy"], "key 'yaw_policy' must be along_velocity or constant, got '" + p + "'");
    }
  }
  if (root["yaw_rad"]) out.yaw_rad = r.number(root["yaw_rad"], "yaw_rad");
  const YAML::Node pieces = root["pieces"];
  if (!pieces || !pieces.IsSequence() || pieces.size() == 0) r.fail(root, "key 'pieces' must be a non-empty list");
  for (const auto& p : pieces) {
    r.keys(p, {"duration_s", "mode", "direction", "coeffs"}, "a piece");
    model::TrajectoryPiece piece;
    if (!p["duration_s"]) r.fail(p, "a piece needs 'duration_s'");
    piece.duration_s = r.number(p["duration_s"], "duration_s");
    if (piece.duration_s <= 0.0) r.fail(p["duration_s"], "key 'duration_s' must be positive");
    if (p["mode"]) {
      const std::string m = p["mode"].Scalar();
      if (m == "aerial") {
        piece.mode = model::Mode::kAerial;
      } else if (m == "terrestrial") {
        piece.mode = model::Mode::kTerrestrial;
      } else {
        r.fail(p["mode"], "key 'mode' must be aerial or terrestrial, got '" + m + "'");
      }
    }
    if (p["direction"]) {
      const double d = r.number(p["direction"], "direction");
      if (d != 1.0 && d != -1.0) r.fail(p["direction"], "key 'direction' must be 1 or -1");
      piece.direction = static_cast<int>(d);
    }
    if (!p["coeffs"] || !p["coeffs"].IsSequence() || p["coeffs"].size() == 0 || p["coeffs"].size() > 6) {
      r.fail(p, "key 'coeffs' must be a list of 1 to 6 [x, y, z] triples");
    }
    for (size_t k = 0; k < p["coeffs"].size(); ++k) {
      const YAML::Node c = p["coeffs"][k];
      if (!c.IsSequence() || c.size() != 3) r.fail(c, "each of 'coeffs' must be [x, y, z]");
      piece.coeffs[k] = {r.number(c[0], "coeffs"), r.number(c[1], "coeffs"), r.number(c[2], "coeffs")};
    }
    out.pieces.push_back(piece);
  }
  return out;
}

TrajectoryFile load_trajectory_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("trajectory file '" + path + "' cannot be opened");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_trajectory_yaml(ss.str(), path);
}

}  // namespace tabv::mission
