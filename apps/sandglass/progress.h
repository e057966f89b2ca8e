// Progress of a run on stderr: a one-line bar redrawn in place on a terminal, plain periodic lines
// otherwise (logs, CI).
#pragma once

#include "core/sim/simulation.h"

namespace sg::app {

class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool terminal) : terminal_(terminal) {}
  void operator()(const Progress& p);
  void finish();  // end the bar's line

 private:
  bool terminal_;
  double last_plain_ = -1;  // wall-clock of the last plain line (steady clock, s)
  bool drew_ = false;
};

bool stderr_is_terminal();

}  // namespace sg::app
