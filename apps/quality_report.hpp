#pragma once
// `graspmap quality CONTACTS.json`: the classical wrench measures (wrench.hpp) of a set of
// point contacts given as JSON (docs/measures.md, "The quality command").
#include <string>

namespace graspmap::cli {

/// Parses the contacts JSON
///   {"contacts":[{"position":[x,y,z],"normal":[x,y,z],"finger":0},...],   ("finger" optional)
///    "friction":0.5, "cone_edges":8, "center":[x,y,z], "torque_scale":rho}   (last four optional)
/// and returns the report (JSON text, ending with a newline): every wrench measure under its
/// printed name plus the parameters used. Normals are inward and normalised on input. Defaults:
/// center = centroid of the contact positions; torque_scale = largest distance of a contact from
/// center (1 when that is below 1e-12); without "finger", each contact is its own finger (for
/// epsilon_linf), with it on every contact, the contacts of one finger come one after another.
/// Throws graspmap::Error naming `source` and the field,
/// e.g. "contacts.json: contacts[2].normal: must be a non-zero finite 3-vector".
std::string quality_report_json(const std::string& json_text, const std::string& source);

}  // namespace graspmap::cli
