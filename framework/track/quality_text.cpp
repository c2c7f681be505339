#include "framework/track/quality_text.h"

#include <cmath>
#include <cstdio>

namespace lp {

std::string reference_ratio(double z, const QualityReference& ref) {
  char buf[64] = "";
  if (ref.value > 0.0) std::snprintf(buf, sizeof buf, " (%.3f %s)", z / ref.value, ref.label.c_str());
  else if (ref.value == 0.0) std::snprintf(buf, sizeof buf, " (%s 0)", ref.label.c_str());
  return buf;
}

std::string reference_statement(const QualityReference& ref, const std::string& found) {
  if (!std::isfinite(ref.value)) return ref.label + " unknown";
  char buf[224];
  std::snprintf(buf, sizeof buf, "%s = %.6f%s%s%s%s", ref.label.c_str(), ref.value, ref.proven ? "" : " (",
                ref.proven ? "" : ref.kind.c_str(), found.c_str(), ref.proven ? "" : ")");
  return buf;
}

}  // namespace lp
