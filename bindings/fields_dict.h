#pragma once
// Stats and reports cross to Python as dicts keyed by their C++ field names (docs/pygamer.md lists
// them). GAMER_FIELD(s, name) is the entry {"name", s.name}: the key is the field's own name,
// written once, so a key cannot drift from the field it reads. fields_dict / put_fields make or
// extend a dict from such entries in their order, the order Python shows them in. A key that is
// not a field's name (n_vertices for QualityReport::vertices) is assigned as before.
#include <pybind11/pybind11.h>

#include <initializer_list>
#include <utility>

namespace gamer::bindings {

using Field = std::pair<const char*, pybind11::object>;

inline void put_fields(pybind11::dict& d, std::initializer_list<Field> fields) {
  for (const Field& f : fields) d[f.first] = f.second;
}

inline pybind11::dict fields_dict(std::initializer_list<Field> fields) {
  pybind11::dict d;
  put_fields(d, fields);
  return d;
}

}  // namespace gamer::bindings

#define GAMER_FIELD(s, name) ::gamer::bindings::Field(#name, ::pybind11::cast((s).name))
