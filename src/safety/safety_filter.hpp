#pragma once
/// The core the safety stage (SafetyStage::apply) and the free function safe_commands() both run:
/// follower i's half-planes against its neighbours, collected in a list that lives on the stack
/// for the usual few. Internal: the public face is ptnsb/safety/safe_commands.hpp.
#include <array>
#include <span>
#include <vector>

#include "ptnsb/geometry/neighbour_grid.hpp"
#include "ptnsb/safety/safe_commands.hpp"
#include "ptnsb/safety/safe_velocity.hpp"

namespace ptnsb::safety_filter {

/// Follower i's half-planes: on the stack up to kStackConstraints, beyond in a per-thread buffer
/// (one follower at a time per thread).
class ConstraintList {
 public:
  static constexpr std::size_t kStackConstraints = 32;
  ConstraintList() : spill_(spill_buffer()) { spill_.clear(); }
  void add(const HalfPlane& h) {
    if (count_ < on_stack_.size()) {
      on_stack_[count_] = h;
    } else {
      if (count_ == on_stack_.size()) spill_.assign(on_stack_.begin(), on_stack_.end());
      spill_.push_back(h);
    }
    ++count_;
  }
  /// The half-planes added so far, to change in place.
  std::span<HalfPlane> edit() {
    return count_ <= on_stack_.size() ? std::span<HalfPlane>(on_stack_.data(), count_)
                                      : std::span<HalfPlane>(spill_);
  }
  std::span<const HalfPlane> view() const {
    return count_ <= on_stack_.size() ? std::span<const HalfPlane>(on_stack_.data(), count_)
                                      : std::span<const HalfPlane>(spill_);
  }

 private:
  static std::vector<HalfPlane>& spill_buffer() {
    thread_local std::vector<HalfPlane> spill;
    return spill;
  }
  std::array<HalfPlane, kStackConstraints> on_stack_;
  std::vector<HalfPlane>& spill_;
  std::size_t count_ = 0;
};

/// Builds `grid` on `positions` with the cell the neighbour query uses (the reach).
void build_grid(NeighbourGrid& grid, const std::vector<Vec2>& positions, double reach);

/// Follower i's neighbours: those within `reach` of it in `grid` (built by build_grid() on
/// `positions`), with the radii and the filter's margin, dt, k_w and kappa their pair constraints
/// use.
struct NeighbourQuery {
  const NeighbourGrid& grid;
  const std::vector<Vec2>& positions;
  std::span<const double> radii;
  const SafetyFilterDef& filter;
  int i = 0;
  double reach = 0;
};

/// One half-plane per neighbour j of `query`: pair_constraint() with r_i = radii[i], r_j =
/// radii[j] and the filter's margin, dt, k_w and kappa.
void add_neighbour_constraints(const NeighbourQuery& query, ConstraintList& constraints);

/// The same with follower i's share of each pair's allowance from `share_of(j)` (the liveness
/// rule's priorities; 0.5 for every j gives add_neighbour_constraints() bit for bit), calling
/// `visit(j, d)` for every neighbour within reach on the way.
template <class ShareOf, class Visit>
void add_shared_neighbour_constraints(const NeighbourQuery& query, ShareOf&& share_of,
                                      Visit&& visit, ConstraintList& constraints) {
  const int i = query.i;
  const SafetyFilterDef& def = query.filter;
  query.grid.for_each_within(i, query.reach, [&](int j, double d) {
    visit(j, d);
    constraints.add(pair_constraint({.position = query.positions[i],
                                     .other_position = query.positions[j],
                                     .radius = query.radii[i],
                                     .other_radius = query.radii[j],
                                     .margin = def.margin,
                                     .dt = def.dt,
                                     .disturbance = def.k_w,
                                     .index = i,
                                     .other_index = j,
                                     .kappa = def.kappa,
                                     .share = share_of(j)}));
  });
}

}  // namespace ptnsb::safety_filter
