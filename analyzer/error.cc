#include "analyzer/error.h"

namespace graspscore {

std::string InputMessage(const std::string& where, const std::string& field,
                         const std::string& what) {
  std::string msg = where;
  if (!field.empty()) {
    if (!msg.empty()) msg.append(": ");
    msg.append(field);
  }
  msg.append(": ");
  msg.append(what);
  return msg;
}

void ThrowInput(const std::string& where, const std::string& field, const std::string& what) {
  throw InputError(InputMessage(where, field, what));
}

}  // namespace graspscore
