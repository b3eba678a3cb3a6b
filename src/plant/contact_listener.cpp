#include "ptnsb/plant/contact_listener.hpp"

#include <box2d/b2_body.h>
#include <box2d/b2_contact.h>
#include <box2d/b2_fixture.h>

#include <algorithm>

namespace ptnsb {

int follower_index(const b2Body* body) {
  const auto tag = const_cast<b2Body*>(body)->GetUserData().pointer;
  return tag == 0 ? -1 : static_cast<int>(tag - 1);
}

void set_follower_index(b2Body* body, int index) {
  body->GetUserData().pointer = static_cast<uintptr_t>(index) + 1;
}

void ContactListener::BeginContact(b2Contact* contact) {
  if (!contact->IsTouching()) return;
  int a = follower_index(contact->GetFixtureA()->GetBody());
  int b = follower_index(contact->GetFixtureB()->GetBody());
  if (a < 0 || b < 0) return;
  if (a > b) std::swap(a, b);
  b2WorldManifold manifold;
  contact->GetWorldManifold(&manifold);
  const b2Vec2 point = contact->GetManifold()->pointCount > 0 ? manifold.points[0]
                                                               : contact->GetFixtureA()->GetBody()->GetPosition();
  events_.push_back({step_, time_, a, b, Vec2(point.x, point.y)});
}

}  // namespace ptnsb
