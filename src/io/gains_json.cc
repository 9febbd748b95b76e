#include "io/gains_json.h"

namespace tstune {

Gains ParseGains(JsonReader r, const Gains& defaults) {
  Gains g = defaults;
  for (const char* name : GainNames()) *GainByName(&g, name) = r.Number(name, *GainByName(&g, name));
  r.Finish();
  for (const char* name : GainNames()) {
    std::string rule;
    const double v = *GainByName(&g, name);
    const bool admissible = GainSatisfiesRule(name, v, &rule);  // fills rule: call before Require
    Require(admissible, r.Field(name), v, "satisfy " + rule);
  }
  return g;
}

}  // namespace tstune
