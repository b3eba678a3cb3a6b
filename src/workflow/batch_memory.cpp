#include "workflow/batch_memory.hpp"

#include <cstdio>
#include <map>

#include "base/shared_step_values.hpp"

#include "workflow/output_estimate.hpp"
#include "workflow/run_folder.hpp"

namespace ptnsb::workflow {

double batch_memory_bytes(const BatchDef& def) {
  const bool box2d = def.plant == BatchPlant::box2d;
  double bytes = 0;
  std::map<const Model*, int> worlds_of;
  for (const std::shared_ptr<const Model>& model : def.models) {
    if (model == nullptr) continue;  // Batch's own check names the world
    // positions, velocities, estimates (2 doubles each), formation errors, done, and the leader
    bytes += world_memory_bytes(*model, box2d) + model->follower_count() * 7.0 * 8 + 17;
    // A Model of several worlds: its two tables of shared per-step values (Batch).
    if (++worlds_of[model.get()] == 2 && model->step_count() <= SharedStepValues::kMaxSteps) {
      bytes += 2 * SharedStepValues::bytes(model->step_count());
    }
  }
  return bytes;
}

void check_batch_fits(const BatchDef& def, const std::string& prefix) {
  const double available = available_memory_bytes();
  if (available < 0 || def.models.empty()) return;
  const double needed = batch_memory_bytes(def);
  if (needed <= available) return;
  const double worlds = static_cast<double>(def.models.size());
  const double per_world = needed / worlds;
  char text[640];
  std::snprintf(text, sizeof text,
                "%.0f worlds would need about %s (%.0f bytes: about %s per world of %d followers "
                "on the %s plant), more than the %s (%.0f bytes) available (MemAvailable in "
                "/proc/meminfo); at most %.0f such worlds fit: make fewer worlds, or step them in "
                "blocks; nothing was made",
                worlds, describe_bytes(needed).c_str(), needed, describe_bytes(per_world).c_str(),
                def.models.front() ? def.models.front()->follower_count() : 0,
                def.plant == BatchPlant::box2d ? "box2d" : "integrator",
                describe_bytes(available).c_str(), available,
                per_world > 0 ? static_cast<double>(static_cast<long>(available / per_world)) : 0);
  throw RunRefused(Refusal::no_memory, prefix + text);
}

}  // namespace ptnsb::workflow
