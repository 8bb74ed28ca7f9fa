#include "coupling/drag.hpp"

#include "core/error.hpp"

namespace sandflow::coupling {

DragLaw drag_law_from_string(const std::string& s) {
  if (s == "syamlal_obrien") return DragLaw::syamlal_obrien;
  if (s == "di_felice") return DragLaw::di_felice;
  if (s == "gidaspow") return DragLaw::gidaspow;
  if (s == "beetstra") return DragLaw::beetstra;
  throw InputError("unknown drag law '" + s +
                   "' (allowed: syamlal_obrien, di_felice, gidaspow, beetstra)");
}

const char* to_string(DragLaw law) {
  switch (law) {
    case DragLaw::di_felice: return "di_felice";
    case DragLaw::gidaspow: return "gidaspow";
    case DragLaw::beetstra: return "beetstra";
    case DragLaw::syamlal_obrien: break;
  }
  return "syamlal_obrien";
}

}  // namespace sandflow::coupling
