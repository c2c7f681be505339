#pragma once
// How z and the objective's quality reference read in text, the same in optimize's progress lines
// and in `lightplan score`.
#include <string>

#include "framework/objective/objective.h"

namespace lp {

// z's share of the reference, " (1.234 z_LB)": nothing where there is none (NaN); a reference
// of 0 (a binary drawing's z_LB) has no ratio, " (z_LB 0)".
std::string reference_ratio(double z, const QualityReference& ref);

// "z_LB = 0.123456", "z_ht = 0.010946 (reached, not a bound<found>)" or "z_ht unknown": `found`
// is appended to an unproven reference's kind ("; found in 0.5 s, before the run clock").
std::string reference_statement(const QualityReference& ref, const std::string& found = "");

}  // namespace lp
