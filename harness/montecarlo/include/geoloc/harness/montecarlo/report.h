#pragma once
// Plain-text tables in the paper's shape (Tables II-V).
#include <ostream>

#include "geoloc/harness/montecarlo/monte_carlo.h"

namespace geoloc::harness {

void PrintMonteCarloTables(std::ostream& os, const MonteCarloResult& result);

}  // namespace geoloc::harness
