// The closing lines `sandglass study` prints: per outlet W and h/D0, the replicas left out (stderr), the
// Beverloo fits, the cost and the files written.
#pragma once

#include <string>

#include "core/study/study_output.h"

namespace sg::app {

// Prints the lines for `report` (d: the largest grain diameter, m; out: the study's folder). Returns
// how many replicas were stopped as unstable.
int print_study(const StudyReport& report, double d, const std::string& out);

}  // namespace sg::app
