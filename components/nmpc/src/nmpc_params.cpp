#include "tabv/nmpc/nmpc_params.hpp"

#include "tabv/config/config.hpp"

namespace tabv {
namespace nmpc {

bool NmpcParams::IsValid(std::string* error) const { return config::is_valid(*this, error); }

}  // namespace nmpc
}  // namespace tabv
