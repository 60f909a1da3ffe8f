// What a run reports: RunResult and StopReason, StepReport (a step's forces and commands),
// events, and the energy ledger's LedgerTotals.
#pragma once

#include "engine/ledger.hpp"
#include "engine/run.hpp"
