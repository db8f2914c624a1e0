// The ConstraintSet of an OpenSim model, read and written: coordinate couplers in full, other
// classes read by name (check_writable refuses to write them).
#include "osim_internal.hpp"
#include "osim_write_internal.hpp"

namespace msk::io::osim::detail {

std::vector<Constraint> read_constraints(const Reader& reader, const XMLElement& model) {
  std::vector<Constraint> out;
  for (const XMLElement* e : set_objects(Reader::child(model, "ConstraintSet"))) {
    Constraint c;
    c.class_name = e->Name();
    c.name = e->Attribute("name") != nullptr ? e->Attribute("name") : "";
    c.enforced = Reader::child(*e, "isEnforced") != nullptr ? reader.boolean_or(*e, "isEnforced", true)
                                                            : !reader.boolean_or(*e, "isDisabled", false);
    if (c.class_name == "CoordinateCouplerConstraint") {
      const std::string independent = Reader::text(reader.require(*e, "independent_coordinate_names"));
      for (const auto word : model_xml::split_words(independent)) c.independent_coordinates.emplace_back(word);
      c.dependent_coordinate = Reader::text(reader.require(*e, "dependent_coordinate_name"));
      if (c.independent_coordinates.empty() || c.dependent_coordinate.empty())
        reader.fail(*e, "a coordinate coupler needs an independent and a dependent coordinate");
      const auto f = find_function(reader, *e, "coupled_coordinates_function");
      if (!f) reader.fail(*e, "a coordinate coupler without its coupled_coordinates_function");
      c.function = *f;
      c.scale_factor = reader.number_or(*e, "scale_factor", 1.0);
    }
    out.push_back(std::move(c));
  }
  return out;
}

void write_coupler(XmlOut& out, const Constraint& c) {
  out.open("CoordinateCouplerConstraint", c.name);
  out.leaf("isEnforced", c.enforced);
  out.open("coupled_coordinates_function");
  write_function(out, c.function, nullptr);
  out.close();
  std::string independent;
  for (const auto& name : c.independent_coordinates) independent += (independent.empty() ? "" : " ") + name;
  out.leaf("independent_coordinate_names", independent);
  out.leaf("dependent_coordinate_name", c.dependent_coordinate);
  out.leaf("scale_factor", c.scale_factor);
  out.close();
}

}  // namespace msk::io::osim::detail
