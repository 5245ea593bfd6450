#pragma once
// What a coil fault does to a driven coil (the bogie's coil amplifier, Maggy's H-bridge): the
// amplifier components take it from the fault layer (fault_layer.hpp) at step boundaries.

#include <cstddef>
#include <limits>

namespace maglev {

struct CoilCondition {
  bool open = false;          // circuit open: no current flows
  bool shorted = false;       // terminals shorted: 0 V across the coil, the current decays
  double supply_scale = 1.0;  // the supply at this fraction of its voltage
  double current_limit_a =
      std::numeric_limits<double>::infinity();  // a lower limit than the driver's
  bool operator==(const CoilCondition&) const = default;
};

// A component with driven coils that coil faults can reach.
class CoilFaultTarget {
 public:
  virtual ~CoilFaultTarget() = default;
  virtual std::size_t coil_count() const = 0;
  virtual void set_coil_condition(std::size_t coil, const CoilCondition& condition) = 0;
};

}  // namespace maglev
