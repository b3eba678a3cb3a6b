#pragma once
/// Box2D's own contact reports: the collision check that does not trust the controller.
#include <box2d/b2_body.h>
#include <box2d/b2_fixture.h>
#include <box2d/b2_world_callbacks.h>

#include <unordered_map>
#include <utility>
#include <vector>

#include "ptnsb/model/contact_event.hpp"

namespace ptnsb {

/// Records every contact that begins touching between two follower bodies, or a follower and an
/// obstacle body, (BeginContact with
/// IsTouching). Followers are recognised by a map from body to index, so the bodies' user data
/// stays the user's; contacts with other bodies of a user's world are ignored.
class ContactListener : public b2ContactListener {
 public:
  /// `followers[i]` is follower i.
  /// `obstacles` pairs each obstacle fixture with the index k of its Model::obstacles[k]: contacts
  /// of a follower with it are recorded with ContactEvent::obstacle = k.
  explicit ContactListener(const std::vector<b2Body*>& followers,
                           const std::vector<std::pair<b2Fixture*, int>>& obstacles = {});
  /// Step and time (its start, t0 + step dt) stamped on contacts that begin during the next
  /// World::Step. Box2D finds them at the start of World::Step, in the positions of that instant.
  void set_step(long step, double time) {
    step_ = step;
    time_ = time;
  }
  void BeginContact(b2Contact* contact) override;

  const std::vector<ContactEvent>& events() const { return events_; }

 private:
  int index_of(const b2Body* body) const;
  long step_ = 0;
  double time_ = 0;
  std::unordered_map<const b2Body*, int> index_;
  std::unordered_map<const b2Fixture*, int> obstacle_index_;
  std::vector<ContactEvent> events_;
};

}  // namespace ptnsb
