#include "tabv/runtime/names.hpp"

#include <cctype>

#include "tabv/runtime/error.hpp"

namespace tabv {

namespace {
bool valid_segment_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

bool set_why(std::string* why, const std::string& text) {
  if (why != nullptr) *why = text;
  return false;
}
}  // namespace

bool is_valid_topic_name(const std::string& name, std::string* why) {
  if (name.empty()) return set_why(why, "the name is empty");
  std::string rest = name;
  if (rest.rfind("~/", 0) == 0) {
    rest = rest.substr(2);
  } else if (rest[0] == '/') {
    rest = rest.substr(1);
  }
  if (rest.empty()) return set_why(why, "the name has no segment after its prefix");
  if (rest.back() == '/') return set_why(why, "the name ends with '/'");
  char prev = '/';
  for (char c : rest) {
    if (c == '/') {
      if (prev == '/') return set_why(why, "the name has an empty segment ('//')");
    } else if (!valid_segment_char(c)) {
      return set_why(why, std::string("the name has the character '") + c +
                              "' (allowed: letters, digits, '_', '/', a leading '~/')");
    }
    prev = c;
  }
  return true;
}

bool is_valid_namespace(const std::string& ns, std::string* why) {
  if (ns == "/") return true;
  if (ns.empty() || ns[0] != '/') return set_why(why, "a namespace starts with '/'");
  if (ns.rfind("~", 0) == 0 || ns.find('~') != std::string::npos) {
    return set_why(why, "a namespace cannot contain '~'");
  }
  return is_valid_topic_name(ns, why);
}

std::string full_component_name(const std::string& ns, const std::string& name) {
  if (ns.empty() || ns == "/") return "/" + name;
  return ns + "/" + name;
}

std::string resolve_topic_name(const std::string& name, const std::string& ns, const std::string& component_name) {
  std::string why;
  if (!is_valid_topic_name(name, &why)) {
    throw Error("invalid topic name '" + name + "': " + why);
  }
  if (name[0] == '/') return name;
  if (name.rfind("~/", 0) == 0) return full_component_name(ns, component_name) + name.substr(1);
  if (ns.empty() || ns == "/") return "/" + name;
  return ns + "/" + name;
}

std::string remap_topic(const std::string& resolved, const RemapRules& rules) {
  auto it = rules.find(resolved);
  return it == rules.end() ? resolved : it->second;
}

}  // namespace tabv
