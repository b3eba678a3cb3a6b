#include "ptnsb/plant/contact_listener.hpp"

#include <box2d/b2_body.h>
#include <box2d/b2_contact.h>
#include <box2d/b2_fixture.h>

#include <algorithm>

namespace ptnsb {

ContactListener::ContactListener(const std::vector<b2Body*>& followers) {
  index_.reserve(followers.size());
  for (std::size_t i = 0; i < followers.size(); ++i) index_[followers[i]] = static_cast<int>(i);
}

int ContactListener::index_of(const b2Body* body) const {
  const auto found = index_.find(body);
  return found == index_.end() ? -1 : found->second;
}

void ContactListener::BeginContact(b2Contact* contact) {
  if (!contact->IsTouching()) return;
  int a = index_of(contact->GetFixtureA()->GetBody());
  int b = index_of(contact->GetFixtureB()->GetBody());
  if (a < 0 || b < 0) return;
  if (a > b) std::swap(a, b);
  b2WorldManifold manifold;
  contact->GetWorldManifold(&manifold);
  const b2Vec2 point = contact->GetManifold()->pointCount > 0
                           ? manifold.points[0]
                           : contact->GetFixtureA()->GetBody()->GetPosition();
  events_.push_back({step_, time_, a, b, Vec2(point.x, point.y)});
}

}  // namespace ptnsb
