#include "loftsman/hull/hydrostatics.h"

// hydrostatics_rows (hydrostatics.h): the presentation table, one row per quantity with its key,
// unit and meaning (docs/hydrostatics.md).

#include <string>
#include <vector>

namespace loftsman {

std::vector<QuantityRow> hydrostatics_rows(const Hydrostatics& h, const HydrostaticsOptions& o) {
  const std::string L = o.length_unit, A = L + "^2", V = L + "^3", I = L + "^4";
  return {
      {"draft", h.draft, L, "draft at x_ref from the baseline z = 0"},
      {"trim", h.trim, "deg", "trim angle, positive by the stern"},
      {"heel", h.heel, "deg", "heel angle, positive to starboard (y < 0 down)"},
      {"x_ref", h.x_ref, L, "x where the draft is measured: midway between the perpendiculars"},
      {"lpp", h.lpp, L, "length between perpendiculars"},
      {"lwl", h.lwl, L, "waterline length (along the waterplane)"},
      {"bwl", h.bwl, L, "waterline breadth (across the waterplane)"},
      {"volume", h.volume, V, "immersed volume"},
      {"displacement", h.displacement, "t", "mass of the displaced water, density x volume"},
      {"lcb", h.lcb, L, "x of the centre of buoyancy"},
      {"tcb", h.tcb, L, "y of the centre of buoyancy"},
      {"vcb", h.vcb, L, "z of the centre of buoyancy above the baseline (KB)"},
      {"awp", h.awp, A, "waterplane area"},
      {"lcf", h.lcf, L, "x of the centre of flotation (waterplane centroid)"},
      {"tcf", h.tcf, L, "y of the centre of flotation"},
      {"it", h.it, I, "transverse second moment of the waterplane about its centroid"},
      {"il", h.il, I, "longitudinal second moment of the waterplane about its centroid"},
      {"bmt", h.bmt, L, "transverse metacentric radius It / V"},
      {"bml", h.bml, L, "longitudinal metacentric radius Il / V"},
      {"kmt", h.kmt, L, "transverse metacentre above the baseline, KB + BMt"},
      {"kml", h.kml, L, "longitudinal metacentre above the baseline, KB + BMl"},
      {"tpc", h.tpc, "t/cm", "tonnes per cm immersion, density Awp / 100"},
      {"mct", h.mct, "t m/cm",
       o.kg ? "moment to change trim 1 cm, displacement GMl / (100 Lpp)"
            : "moment to change trim 1 cm, displacement BMl / (100 Lpp) (GMl taken as BMl)"},
      {"wetted_surface", h.wetted_surface, A, "wetted surface area"},
      {"am", h.am, A, "midship section area below the waterplane (station x_ref)"},
      {"cb", h.cb, "", "block coefficient V / (Lwl Bwl T)"},
      {"cm", h.cm, "", "midship section coefficient Am / (Bwl T)"},
      {"cp", h.cp, "", "prismatic coefficient V / (Am Lwl)"},
      {"cwp", h.cwp, "", "waterplane coefficient Awp / (Lwl Bwl)"},
      {"cvp", h.cvp, "", "vertical prismatic coefficient V / (Awp T)"},
      {"closure_error", h.closure_error, "",
       "|int n dA + Awp e| / Awp over the wetted surface: 0 for a closed hull"},
  };
}

}  // namespace loftsman
