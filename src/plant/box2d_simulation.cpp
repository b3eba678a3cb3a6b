#include "ptnsb/plant/box2d_simulation.hpp"

#include "ptnsb/model/compile.hpp"
#include "ptnsb/plant/box2d_plant.hpp"

namespace ptnsb {

RunEnd run_simulation(const Model& model, std::span<Monitor* const> monitors,
                      const RunOptions& options) {
  validate(model);  // before any body is made of it
  Box2DPlant plant(model);
  return run_simulation(model, plant, monitors, options);
}

}  // namespace ptnsb
