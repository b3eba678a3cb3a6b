#pragma once
/// Box2D's own contact reports: the collision check that does not trust the controller.
#include <box2d/b2_world_callbacks.h>

#include <vector>

#include "ptnsb/checks/contact_event.hpp"

namespace ptnsb {

/// Records every contact that begins touching between two follower bodies (BeginContact with
/// IsTouching). Bodies are recognised by the follower index stored in their user data (index + 1 in
/// b2BodyUserData::pointer); contacts with other bodies of a user's world are ignored.
class ContactListener : public b2ContactListener {
 public:
  /// Step and time (end of the step) stamped on contacts that begin during the next World::Step.
  void set_step(long step, double time_after_step) {
    step_ = step;
    time_ = time_after_step;
  }
  void BeginContact(b2Contact* contact) override;

  const std::vector<ContactEvent>& events() const { return events_; }

 private:
  long step_ = 0;
  double time_ = 0;
  std::vector<ContactEvent> events_;
};

/// Follower index stored in a body's user data, or -1 for a body that is not a follower.
int follower_index(const class b2Body* body);
/// Marks `body` as follower `index` for the contact listener and the plugin.
void set_follower_index(class b2Body* body, int index);

}  // namespace ptnsb
