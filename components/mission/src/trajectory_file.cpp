#include "tabv/mission/trajectory_file.hpp"

#include <string>

#include "tabv/config/config.hpp"
#include "tabv/model/enum_names.hpp"

namespace tabv::mission {

namespace {

// The file's keys, read by the config loader.
struct PieceSpec {
  double duration_s = 0.0;
  model::Mode mode = model::Mode::kAerial;
  int direction = 1;
  std::vector<Eigen::Vector3d> coeffs;
  template <class V>
  void visit(V& v) {
    v("duration_s", duration_s, {"s", 1e-6, 1e6, "length of the piece", config::kRequired});
    v("mode", mode, {"", {}, {}, "aerial or terrestrial"});
    v("direction", direction, {"", -1, 1, "eta: 1 forward, -1 backward"});
    v("coeffs", coeffs, {"m", {}, {}, "(x, y, z) of tau^0, tau^1, ... in local time", config::kRequired});
  }
  bool check_consistency(std::string* error) const {
    if (direction == 0) {
      *error = "direction: must be 1 or -1";
      return false;
    }
    if (coeffs.empty() || coeffs.size() > model::TrajectoryPiece{}.coeffs.size()) {
      *error = "coeffs: must be a list of 1 to " + std::to_string(model::TrajectoryPiece{}.coeffs.size()) +
               " [x, y, z] triples";
      return false;
    }
    return true;
  }
};

struct TrajectoryFileSpec {
  model::YawPolicy yaw_policy = model::YawPolicy::kAlongVelocity;
  double yaw_rad = 0.0;
  std::vector<PieceSpec> pieces;
  template <class V>
  void visit(V& v) {
    v("yaw_policy", yaw_policy, {"", {}, {}, "heading of aerial pieces"});
    v("yaw_rad", yaw_rad, {"rad", -100.0, 100.0, "aerial heading with yaw_policy constant"});
    v("pieces", pieces, {"", {}, {}, "the polynomial pieces, in order", config::kRequired});
  }
  bool check_consistency(std::string* error) const {
    if (!pieces.empty()) return true;
    *error = "pieces: must be a non-empty list";
    return false;
  }
};

TrajectoryFile from_spec(const TrajectoryFileSpec& spec) {
  TrajectoryFile out;
  out.yaw_policy = spec.yaw_policy;
  out.yaw_rad = spec.yaw_rad;
  for (const PieceSpec& p : spec.pieces) {
    model::TrajectoryPiece piece;
    piece.duration_s = p.duration_s;
    piece.mode = p.mode;
    piece.direction = p.direction;
    for (std::size_t k = 0; k < p.coeffs.size(); ++k) piece.coeffs[k] = p.coeffs[k];
    out.pieces.push_back(piece);
  }
  return out;
}

}  // namespace

TrajectoryFile parse_trajectory_yaml(const std::string& text, const std::string& name) {
  return from_spec(config::load_node<TrajectoryFileSpec>(config::parse_text(text, name), config::Source(name)));
}

TrajectoryFile load_trajectory_file(const std::string& path) {
  return from_spec(
      config::load_node<TrajectoryFileSpec>(config::parse_file(path, "trajectory file"), config::Source(path)));
}

}  // namespace tabv::mission
