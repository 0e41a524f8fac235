// A parameter struct read, checked and written from one list of its numeric fields (name,
// member, range), so that a field is declared once for all three.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analyzer/json_util.h"
#include "analyzer/ranges.h"

namespace graspscore {

template <class T>
struct NumberField {
  const char* name;     // the JSON key
  double T::*member;
  Range range;          // every value read or checked must lie in it
};

template <class T>
using FieldList = std::vector<NumberField<T>>;

// True when `key` names one of the fields.
template <class T>
bool IsField(const FieldList<T>& fields, const std::string& key) {
  for (const auto& f : fields)
    if (key == f.name) return true;
  return false;
}

// Checks every field of `value` against its range; InputError naming `where` and the field.
template <class T>
void CheckFields(const T& value, const FieldList<T>& fields, const std::string& where) {
  for (const auto& f : fields) CheckRange(value.*f.member, f.range, where, f.name);
}

// Reads the fields present in j into `value` (absent ones keep their value), each checked.
template <class T>
void ReadFields(const nlohmann::json& j, const FieldList<T>& fields, const std::string& where, T& value) {
  for (const auto& f : fields)
    value.*f.member = CheckRange(Number(j, f.name, where, value.*f.member), f.range, where, f.name);
}

// Writes every field of `value` into the JSON object j.
template <class T>
void WriteFields(const T& value, const FieldList<T>& fields, nlohmann::json& j) {
  for (const auto& f : fields) j[f.name] = value.*f.member;
}

}  // namespace graspscore
