#include "trainer/methods/method_registry.hpp"

#include <stdexcept>

namespace tdgr {

// Every method, by the id its file gives TDGR_DEFINE_METHOD. Adding a method is its own file and one
// name here.
#define TDGR_METHODS(X) X(finetune) X(multitask) X(single) X(tdgr) X(dgr) X(cril) X(oewc) X(packnet)

#define TDGR_DECLARE_METHOD(id) extern const MethodInfo id##_method;
TDGR_METHODS(TDGR_DECLARE_METHOD)
#undef TDGR_DECLARE_METHOD

const std::vector<const MethodInfo*>& method_registry() {
#define TDGR_METHOD_ROW(id) &id##_method,
  static const std::vector<const MethodInfo*> rows{TDGR_METHODS(TDGR_METHOD_ROW)};
#undef TDGR_METHOD_ROW
  return rows;
}

const MethodInfo* find_method_info(const std::string& name) {
  for (const MethodInfo* m : method_registry())
    if (name == m->name) return m;
  return nullptr;
}

const MethodInfo& method_info(const std::string& name) {
  if (const MethodInfo* m = find_method_info(name)) return *m;
  throw std::runtime_error("--method: unknown method '" + name + "'; valid: " + method_name_list());
}

bool is_method_section(const std::string& section) {
  for (const MethodInfo* m : method_registry())
    if (m->settings_section && section == m->settings_section) return true;
  return false;
}

std::string method_name_list() {
  std::string names;
  for (const MethodInfo* m : method_registry()) names += (names.empty() ? "" : ", ") + std::string(m->name);
  return names;
}

}  // namespace tdgr
