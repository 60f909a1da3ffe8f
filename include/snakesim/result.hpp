// What a run reports: RunResult and StopReason, StepReport (a step's forces and commands),
// events, the observers' interface (RunObserver), and the energy ledger's LedgerTotals.
#pragma once

#include "engine/run.hpp"
#include "engine/run_ledger.hpp"
