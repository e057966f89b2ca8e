// `sandglass run` of several replicas ([replicas] in the scene, or --replicas N): one backend advances
// them all; outputs per replica in DIR/replica_NNN/, replicas.csv and an ensemble summary.json.
#pragma once

#include <chrono>
#include <string>

#include "apps/sandglass/commands.h"
#include "apps/sandglass/run_checkpoints.h"
#include "core/backend/backend.h"
#include "core/scene/scene_loader.h"
#include "core/scene/time_step.h"
#include "core/sim/run_summary.h"

namespace sg::app {

// The shared lines of `check` and `run` (commands.cpp).
void print_scene_header(const Scene& s, const TimeStepReport& ts);
void print_flow(const RunSummary& r);

// Exit 0, or kExitUnstable when a replica was stopped by a failed stability check (the others' outputs
// are complete; replicas.csv and stderr name it).
// Checkpoints, --resume and --from as for one replica (run_checkpoints.h): one checkpoint holds them all.
int run_replicas(const RunStart& rs, const BackendOptions& opt);

}  // namespace sg::app
