// The planner's stop condition: core/common's Interrupt, under the name the planning code uses.
#ifndef SGPLAN_CORE_PLAN_INTERRUPT_H_
#define SGPLAN_CORE_PLAN_INTERRUPT_H_

#include "core/common/interrupt.h"

namespace sgplan::plan {
using common::Interrupt;
}  // namespace sgplan::plan

#endif  // SGPLAN_CORE_PLAN_INTERRUPT_H_
