#pragma once
// The core library: hierarchical state machines with autonomy, lock, pause, preempt and forced
// outcomes. No I/O, no threads, no clock of its own.

#include "tandem/core/autonomy.hpp"
#include "tandem/core/behavior.hpp"
#include "tandem/core/builder.hpp"
#include "tandem/core/clock.hpp"
#include "tandem/core/command.hpp"
#include "tandem/core/error.hpp"
#include "tandem/core/event.hpp"
#include "tandem/core/node.hpp"
#include "tandem/core/outcome.hpp"
#include "tandem/core/parameters.hpp"
#include "tandem/core/registry.hpp"
#include "tandem/core/spec.hpp"
#include "tandem/core/state.hpp"
#include "tandem/core/switch.hpp"
#include "tandem/core/userdata.hpp"
#include "tandem/core/value.hpp"
